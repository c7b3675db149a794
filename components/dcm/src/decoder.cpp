#include "mavi/dcm/decoder.hpp"

#include <algorithm>

#include "mavi/dcm/crc16.hpp"

namespace mavi::dcm {
namespace {

constexpr std::size_t kHeaderBytes = 4;
constexpr std::size_t kPrefixBytes = 7;  // header, ID, LEN

}  // namespace

PacketDecoder::PacketDecoder(std::size_t max_packet_bytes)
    : max_packet_bytes_(std::max<std::size_t>(max_packet_bytes, kPrefixBytes + 3)) {}

void PacketDecoder::feed(std::span<const std::uint8_t> bytes) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  parse();
  // Keep the buffer from growing: drop what was consumed once it is most of it.
  if (begin_ > 4096 && begin_ * 2 > buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(begin_));
    begin_ = 0;
  }
}

std::optional<Packet> PacketDecoder::next() {
  if (ready_.empty()) return std::nullopt;
  Packet p = std::move(ready_.front());
  ready_.pop_front();
  return p;
}

std::optional<std::uint8_t> PacketDecoder::next_crc_failure() {
  if (crc_failures_.empty()) return std::nullopt;
  const std::uint8_t id = crc_failures_.front().id;
  crc_failures_.pop_front();
  return id;
}

std::optional<std::uint64_t> PacketDecoder::next_crc_failure_position() const {
  if (crc_failures_.empty()) return std::nullopt;
  return crc_failures_.front().position;
}

std::size_t PacketDecoder::give_up_partial() {
  const std::size_t before = ready_.size();
  // Only a header-complete candidate is given up; up to 3 trailing bytes kept as a possible header
  // start are not a candidate. One per call: a later candidate may be a packet still arriving.
  if (buffer_.size() - begin_ >= kHeaderBytes) {
    ++begin_;
    ++stats_.length_errors;
    parse();
  }
  return ready_.size() - before;
}

void PacketDecoder::discard_partial() {
  buffer_.clear();
  begin_ = 0;
}

bool PacketDecoder::destuff(const std::uint8_t* body, std::size_t n, Packet& packet) {
  std::vector<std::uint8_t> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(body[i]);
    const std::size_t m = out.size();
    if (m >= 3 && out[m - 3] == 0xFF && out[m - 2] == 0xFF && out[m - 1] == 0xFD) {
      // The sender must have added an FD here; anything else is not a valid packet.
      if (i + 1 >= n || body[i + 1] != 0xFD) return false;
      ++i;  // drop the stuffed FD; the next kept byte cannot complete another FF FF FD here
    }
  }
  if (out.empty()) return false;
  packet.instruction = out[0];
  packet.params.assign(out.begin() + 1, out.end());
  return true;
}

void PacketDecoder::parse() {
  const std::uint8_t* const data = buffer_.data();
  const std::size_t size = buffer_.size();
  while (begin_ < size) {
    // Find the next header.
    std::size_t i = begin_;
    bool found = false;
    for (; i + kHeaderBytes <= size; ++i) {
      if (data[i] == 0xFF && data[i + 1] == 0xFF && data[i + 2] == 0xFD && data[i + 3] == 0x00) {
        found = true;
        break;
      }
    }
    if (!found) {
      // Up to 3 trailing bytes may be the start of a header still arriving: keep them.
      const std::size_t keep_from =
          size >= kHeaderBytes - 1 ? std::max(begin_, size - (kHeaderBytes - 1)) : begin_;
      stats_.garbage_bytes += keep_from - begin_;
      begin_ = keep_from;
      return;
    }
    stats_.garbage_bytes += i - begin_;
    begin_ = i;
    if (size - i < kPrefixBytes) return;  // wait for ID and LEN
    const std::uint8_t id = data[i + 4];
    const std::size_t length = data[i + 5] | (static_cast<std::size_t>(data[i + 6]) << 8);
    if (length < 3 || kPrefixBytes + length > max_packet_bytes_) {
      ++stats_.length_errors;
      ++begin_;
      continue;
    }
    const std::size_t total = kPrefixBytes + length;
    if (size - i < total) return;  // wait for the rest
    const std::uint16_t expected =
        static_cast<std::uint16_t>(data[i + total - 2] | (data[i + total - 1] << 8));
    if (crc16(std::span<const std::uint8_t>(data + i, total - 2)) != expected) {
      ++stats_.crc_errors;
      if (crc_failures_.size() < 64) crc_failures_.push_back({id, stats_.packets});
      ++begin_;
      continue;
    }
    Packet packet;
    packet.id = id;
    if (!destuff(data + i + kPrefixBytes, length - 2, packet)) {
      ++stats_.stuffing_errors;
      ++begin_;
      continue;
    }
    ready_.push_back(std::move(packet));
    ++stats_.packets;
    begin_ = i + total;
  }
}

}  // namespace mavi::dcm
