#pragma once
// The RPLIDAR serial protocol (SLAMTEC, "RPLIDAR Interface Protocol and Application Notes"), as
// the A2 speaks it at 115200 baud, 8N1:
//
//   request     A5 cmd                                  (commands below 0x80: no payload)
//               A5 cmd size payload[size] checksum      (0x80 and above; checksum = XOR of all
//                                                        bytes before it)
//   descriptor  A5 5A len(30 bits) | mode(2 bits) << 30 (4 bytes, little endian) type
//               mode 0: one response of len bytes; mode 1: responses of len bytes until STOP
//   SCAN        descriptor A5 5A 05 00 00 40 81, then 5-byte samples:
//                 byte 0  quality(6) << 2 | !S << 1 | S     S: first sample of a new revolution
//                 byte 1  angle_q6[6:0] << 1 | C            C: check bit, always 1
//                 byte 2  angle_q6[14:7]                    angle = angle_q6 / 64 degrees,
//                 byte 3-4 distance_q2 (little endian)      clockwise seen from above;
//                                                           distance = distance_q2 / 4 mm,
//                                                           0 = no measurement
//   GET_INFO    descriptor A5 5A 14 00 00 00 04, 20 bytes: model, firmware minor, firmware
//               major, hardware, serial number (16)
//   GET_HEALTH  descriptor A5 5A 03 00 00 00 06, 3 bytes: status (0 good, 1 warning, 2 error),
//               error code (2, little endian)
//   GET_SAMPLERATE descriptor A5 5A 04 00 00 00 15, 4 bytes: standard and express sample
//               durations in µs (2 bytes each)
//   STOP, RESET no response (RESET reboots: the device prints its boot banner as text)
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mavi::lidar {

inline constexpr std::uint8_t kSync = 0xA5;
inline constexpr std::uint8_t kSync2 = 0x5A;

enum class Command : std::uint8_t {
  kStop = 0x25,
  kReset = 0x40,
  kScan = 0x20,
  kForceScan = 0x21,
  kGetInfo = 0x50,
  kGetHealth = 0x52,
  kGetSampleRate = 0x59,
};

// Response data types of the descriptors.
inline constexpr std::uint8_t kTypeScan = 0x81;
inline constexpr std::uint8_t kTypeInfo = 0x04;
inline constexpr std::uint8_t kTypeHealth = 0x06;
inline constexpr std::uint8_t kTypeSampleRate = 0x15;

std::vector<std::uint8_t> encode_request(std::uint8_t command,
                                         std::span<const std::uint8_t> payload = {});

struct Request {
  std::uint8_t command = 0;
  std::vector<std::uint8_t> payload;
};

// The device's side: requests out of a byte stream; bytes before an A5, and requests with a bad
// checksum, are skipped (and counted).
class RequestDecoder {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  std::optional<Request> next();
  std::uint64_t skipped_bytes() const { return skipped_; }

 private:
  std::deque<std::uint8_t> buffer_;
  std::deque<Request> ready_;
  std::uint64_t skipped_ = 0;
};

struct Descriptor {
  std::uint32_t length = 0;  // 30 bits
  std::uint8_t mode = 0;     // 0 single, 1 multiple
  std::uint8_t type = 0;
};
std::array<std::uint8_t, 7> encode_descriptor(const Descriptor& d);
// Nothing unless `bytes` is a descriptor (A5 5A ...).
std::optional<Descriptor> decode_descriptor(std::span<const std::uint8_t, 7> bytes);

struct Sample {
  bool start = false;        // first sample of a revolution
  std::uint8_t quality = 0;  // 0..63
  std::uint16_t angle_q6 = 0;
  std::uint16_t distance_q2 = 0;
  double angle_deg() const { return angle_q6 / 64.0; }
  double distance_m() const { return distance_q2 / 4000.0; }
};
std::array<std::uint8_t, 5> encode_sample(const Sample& s);
// Nothing if the check bit is not set or S and !S agree: not a sample (or not aligned on one).
std::optional<Sample> decode_sample(std::span<const std::uint8_t, 5> bytes);

struct DeviceInfo {
  std::uint8_t model = 0, firmware_minor = 0, firmware_major = 0, hardware = 0;
  std::array<std::uint8_t, 16> serial{};
  std::string serial_hex() const;
};
struct Health {
  std::uint8_t status = 0;  // 0 good, 1 warning, 2 error
  std::uint16_t error_code = 0;
};
struct SampleRate {
  std::uint16_t standard_us = 0, express_us = 0;
};

std::vector<std::uint8_t> encode(const DeviceInfo& info);
std::vector<std::uint8_t> encode(const Health& health);
std::vector<std::uint8_t> encode(const SampleRate& rate);
std::optional<DeviceInfo> decode_info(std::span<const std::uint8_t> data);
std::optional<Health> decode_health(std::span<const std::uint8_t> data);
std::optional<SampleRate> decode_sample_rate(std::span<const std::uint8_t> data);

// The host's side of a scan: 5-byte samples out of a byte stream that may hold garbage (a
// restarted device's banner, line noise). A candidate that fails the checks loses its first byte
// and the search goes on, so the stream realigns on the next good sample. The protocol's checks
// (the start flag and its inverse, the check bit) pass one random 5-byte window in four, so after
// losing the alignment a window counts only when the two windows after it check out as well (one
// in 64 for garbage); while aligned, each window that checks out counts.
class SampleStream {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  std::optional<Sample> next();
  std::uint64_t rejected_bytes() const { return rejected_; }
  void clear() {
    buffer_.clear();
    aligned_ = false;
  }

 private:
  std::optional<Sample> at(std::size_t offset) const;
  std::deque<std::uint8_t> buffer_;
  std::uint64_t rejected_ = 0;
  bool aligned_ = false;
};

}  // namespace mavi::lidar
