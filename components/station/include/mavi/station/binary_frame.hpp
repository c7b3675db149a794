#pragma once
// The station's binary WebSocket frames (PROTOCOL.md, "Station -> page (binary)"):
//
//   u8 kind | 3 zero bytes | u32 meta_len (little-endian) | meta_len bytes of UTF-8 JSON | payload
//
// The 8-byte head keeps the JSON and the payload where a DataView reads them without copying, and
// the page needs no parser but JSON.parse. One frame is built once per picture and shared by every
// page that watches it.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mavi::station {

enum class FrameKind : std::uint8_t { kVideo = 1, kMap = 2 };

inline constexpr std::size_t kFrameHeadBytes = 8;

// The whole frame. `payload` may be empty.
std::vector<std::uint8_t> encode_frame(FrameKind kind, std::string_view meta_json,
                                       std::span<const std::uint8_t> payload);

struct DecodedFrame {
  std::uint8_t kind = 0;
  std::string meta;                       // the JSON text
  std::span<const std::uint8_t> payload;  // into the decoded buffer
};

// nullopt when the frame is shorter than its head says, or the three pad bytes are not zero.
std::optional<DecodedFrame> decode_frame(std::span<const std::uint8_t> frame);

}  // namespace mavi::station
