#include "mavi/lidar/rplidar_protocol.hpp"

#include <cstdio>

namespace mavi::lidar {

std::vector<std::uint8_t> encode_request(std::uint8_t command,
                                         std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out{kSync, command};
  if (command < 0x80) return out;
  out.push_back(static_cast<std::uint8_t>(payload.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  std::uint8_t checksum = 0;
  for (std::uint8_t b : out) checksum ^= b;
  out.push_back(checksum);
  return out;
}

void RequestDecoder::feed(std::span<const std::uint8_t> bytes) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  while (!buffer_.empty()) {
    if (buffer_.front() != kSync) {
      buffer_.pop_front();
      ++skipped_;
      continue;
    }
    if (buffer_.size() < 2) return;
    const std::uint8_t command = buffer_[1];
    if (command < 0x80) {
      ready_.push_back({command, {}});
      buffer_.erase(buffer_.begin(), buffer_.begin() + 2);
      continue;
    }
    if (buffer_.size() < 3) return;
    const std::size_t size = buffer_[2];
    if (buffer_.size() < 4 + size) return;
    std::uint8_t checksum = 0;
    for (std::size_t i = 0; i < 3 + size; ++i) checksum ^= buffer_[i];
    if (checksum != buffer_[3 + size]) {
      buffer_.pop_front();
      ++skipped_;
      continue;
    }
    ready_.push_back({command, std::vector<std::uint8_t>(
                                   buffer_.begin() + 3,
                                   buffer_.begin() + 3 + static_cast<std::ptrdiff_t>(size))});
    buffer_.erase(buffer_.begin(), buffer_.begin() + 4 + static_cast<std::ptrdiff_t>(size));
  }
}

std::optional<Request> RequestDecoder::next() {
  if (ready_.empty()) return std::nullopt;
  Request r = std::move(ready_.front());
  ready_.pop_front();
  return r;
}

std::array<std::uint8_t, 7> encode_descriptor(const Descriptor& d) {
  const std::uint32_t word = (d.length & 0x3FFFFFFF) | (static_cast<std::uint32_t>(d.mode) << 30);
  return {kSync,
          kSync2,
          static_cast<std::uint8_t>(word),
          static_cast<std::uint8_t>(word >> 8),
          static_cast<std::uint8_t>(word >> 16),
          static_cast<std::uint8_t>(word >> 24),
          d.type};
}

std::optional<Descriptor> decode_descriptor(std::span<const std::uint8_t, 7> b) {
  if (b[0] != kSync || b[1] != kSync2) return std::nullopt;
  const std::uint32_t word =
      b[2] | (b[3] << 8) | (b[4] << 16) | (static_cast<std::uint32_t>(b[5]) << 24);
  return Descriptor{word & 0x3FFFFFFF, static_cast<std::uint8_t>(word >> 30), b[6]};
}

std::array<std::uint8_t, 5> encode_sample(const Sample& s) {
  const std::uint8_t flags = s.start ? 0x01 : 0x02;
  return {static_cast<std::uint8_t>((s.quality & 0x3F) << 2 | flags),
          static_cast<std::uint8_t>((s.angle_q6 & 0x7F) << 1 | 1),
          static_cast<std::uint8_t>(s.angle_q6 >> 7), static_cast<std::uint8_t>(s.distance_q2),
          static_cast<std::uint8_t>(s.distance_q2 >> 8)};
}

std::optional<Sample> decode_sample(std::span<const std::uint8_t, 5> b) {
  const bool start = b[0] & 0x01, inverse = b[0] & 0x02;
  if (start == inverse || !(b[1] & 0x01)) return std::nullopt;
  Sample s;
  s.start = start;
  s.quality = b[0] >> 2;
  s.angle_q6 = static_cast<std::uint16_t>((b[1] >> 1) | (b[2] << 7));
  s.distance_q2 = static_cast<std::uint16_t>(b[3] | (b[4] << 8));
  if (s.angle_q6 >= 360 * 64) return std::nullopt;  // no angle of a turn
  return s;
}

std::string DeviceInfo::serial_hex() const {
  std::string out;
  char buf[3];
  for (std::uint8_t b : serial) {
    std::snprintf(buf, sizeof buf, "%02X", b);
    out += buf;
  }
  return out;
}

std::vector<std::uint8_t> encode(const DeviceInfo& info) {
  std::vector<std::uint8_t> out{info.model, info.firmware_minor, info.firmware_major,
                                info.hardware};
  out.insert(out.end(), info.serial.begin(), info.serial.end());
  return out;
}

std::vector<std::uint8_t> encode(const Health& h) {
  return {h.status, static_cast<std::uint8_t>(h.error_code),
          static_cast<std::uint8_t>(h.error_code >> 8)};
}

std::vector<std::uint8_t> encode(const SampleRate& r) {
  return {static_cast<std::uint8_t>(r.standard_us), static_cast<std::uint8_t>(r.standard_us >> 8),
          static_cast<std::uint8_t>(r.express_us), static_cast<std::uint8_t>(r.express_us >> 8)};
}

std::optional<DeviceInfo> decode_info(std::span<const std::uint8_t> d) {
  if (d.size() != 20) return std::nullopt;
  DeviceInfo info{d[0], d[1], d[2], d[3], {}};
  for (int i = 0; i < 16; ++i) info.serial[i] = d[4 + i];
  return info;
}

std::optional<Health> decode_health(std::span<const std::uint8_t> d) {
  if (d.size() != 3 || d[0] > 2) return std::nullopt;
  return Health{d[0], static_cast<std::uint16_t>(d[1] | (d[2] << 8))};
}

std::optional<SampleRate> decode_sample_rate(std::span<const std::uint8_t> d) {
  if (d.size() != 4) return std::nullopt;
  return SampleRate{static_cast<std::uint16_t>(d[0] | (d[1] << 8)),
                    static_cast<std::uint16_t>(d[2] | (d[3] << 8))};
}

void SampleStream::feed(std::span<const std::uint8_t> bytes) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Sample> SampleStream::at(std::size_t offset) const {
  const std::array<std::uint8_t, 5> candidate{buffer_[offset], buffer_[offset + 1],
                                              buffer_[offset + 2], buffer_[offset + 3],
                                              buffer_[offset + 4]};
  return decode_sample(candidate);
}

std::optional<Sample> SampleStream::next() {
  while (buffer_.size() >= 5) {
    if (!aligned_ && buffer_.size() < 15)
      return std::nullopt;  // wait for the two windows that confirm
    auto s = at(0);
    if (s && !aligned_ && !(at(5) && at(10))) s.reset();
    if (s) {
      aligned_ = true;
      buffer_.erase(buffer_.begin(), buffer_.begin() + 5);
      return s;
    }
    aligned_ = false;
    buffer_.pop_front();
    ++rejected_;
  }
  return std::nullopt;
}

}  // namespace mavi::lidar
