#include "mavi/station/binary_frame.hpp"

namespace mavi::station {

std::vector<std::uint8_t> encode_frame(FrameKind kind, std::string_view meta_json,
                                       std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out;
  out.reserve(kFrameHeadBytes + meta_json.size() + payload.size());
  out.push_back(static_cast<std::uint8_t>(kind));
  out.insert(out.end(), 3, 0);
  const auto n = static_cast<std::uint32_t>(meta_json.size());
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<std::uint8_t>(n >> shift));
  out.insert(out.end(), meta_json.begin(), meta_json.end());
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

std::optional<DecodedFrame> decode_frame(std::span<const std::uint8_t> frame) {
  if (frame.size() < kFrameHeadBytes || frame[1] != 0 || frame[2] != 0 || frame[3] != 0)
    return std::nullopt;
  std::uint32_t n = 0;
  for (int i = 0; i < 4; ++i) n |= std::uint32_t{frame[4 + i]} << (8 * i);
  if (n > frame.size() - kFrameHeadBytes) return std::nullopt;
  DecodedFrame d;
  d.kind = frame[0];
  d.meta.assign(reinterpret_cast<const char*>(frame.data() + kFrameHeadBytes), n);
  d.payload = frame.subspan(kFrameHeadBytes + n);
  return d;
}

}  // namespace mavi::station
