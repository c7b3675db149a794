#pragma once
// The simulated serial line: a Unix-domain SOCK_SEQPACKET socket that stands in for a tty when
// the devices on the other end are simulated.
//
// Why not a pseudo-terminal: a pty hands every write to the other side through the kernel's tty
// flip buffer, whose work runs on an unbound kworker at normal priority (seen with perf's
// sched_wakeup: two kworker wake-ups per request and reply). On a busy machine that kworker waits
// behind every other normal-priority task, so replies miss the DCM's 1.5 ms window however high
// the DCM's and the simulator's own priorities are. A Unix socket's write wakes the reader
// directly: the line's timing is then set by the simulator's real-time serving thread alone.
//
// What a line carries besides bytes is its speed, which a tty keeps in termios. Every record is
// one kind byte and its payload:
//   kBytes     the bytes that crossed the line, in order (up to kMaxPayload per record);
//   kSettings  the baud rate, 4 bytes little-endian: the port sends it on connecting and on every
//              change; the device answers the first with its own, which tells the port that the
//              device is there and that the line is its (a device already serving a port closes a
//              second one without an answer, as TIOCEXCL refuses a second open of a tty).
// The record boundaries carry no meaning: a reader joins the bytes as a tty would.
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>

namespace mavi::serial::socket_line {

enum class Record : std::uint8_t { kBytes = 0, kSettings = 1 };

constexpr std::size_t kMaxPayload = 4096;
constexpr std::size_t kMaxRecord = kMaxPayload + 1;

inline std::array<std::uint8_t, 5> settings_record(std::uint32_t baud) {
  return {static_cast<std::uint8_t>(Record::kSettings), static_cast<std::uint8_t>(baud),
          static_cast<std::uint8_t>(baud >> 8), static_cast<std::uint8_t>(baud >> 16),
          static_cast<std::uint8_t>(baud >> 24)};
}

// The baud rate of a settings record; nullopt for any other record or a malformed one.
inline std::optional<std::uint32_t> baud_of(std::span<const std::uint8_t> record) {
  if (record.size() != 5 || record[0] != static_cast<std::uint8_t>(Record::kSettings))
    return std::nullopt;
  return static_cast<std::uint32_t>(record[1]) | static_cast<std::uint32_t>(record[2]) << 8 |
         static_cast<std::uint32_t>(record[3]) << 16 | static_cast<std::uint32_t>(record[4]) << 24;
}

// Cuts `bytes` into kBytes records of up to kMaxPayload each and hands each to `send` (taking the
// record's span, returning false when it could not be sent); false at the first that fails.
template <class Send>
bool send_as_records(std::span<const std::uint8_t> bytes, Send&& send) {
  std::array<std::uint8_t, kMaxRecord> record;
  record[0] = static_cast<std::uint8_t>(Record::kBytes);
  for (std::size_t at = 0; at < bytes.size(); at += kMaxPayload) {
    const std::size_t n = std::min(kMaxPayload, bytes.size() - at);
    std::memcpy(record.data() + 1, bytes.data() + at, n);
    if (!send(std::span<const std::uint8_t>(record.data(), n + 1))) return false;
  }
  return true;
}

// The last record received, and how much of its line bytes a reader has taken: both ends read
// records whole (a SEQPACKET read shorter than the record would lose the rest) and hand the bytes
// out as a tty would, as much as the reader's buffer holds.
class ReceivedRecord {
 public:
  // Where to receive the next record (kMaxRecord bytes).
  std::span<std::uint8_t> space() { return buffer_; }
  // The record of `n` bytes now in space(): line bytes become readable; any other record is
  // returned whole, for the caller to act on (settings), and nothing becomes readable.
  std::span<const std::uint8_t> accept(std::size_t n) {
    if (n > 0 && buffer_[0] == static_cast<std::uint8_t>(Record::kBytes)) {
      size_ = n;
      at_ = 1;
      return {};
    }
    clear();
    return std::span(buffer_.data(), n);
  }
  bool drained() const { return at_ >= size_; }
  // Copies out what is left of the line bytes, as much as `out` holds.
  std::size_t take(std::span<std::uint8_t> out) {
    const std::size_t n = std::min(out.size(), size_ - std::min(at_, size_));
    std::memcpy(out.data(), buffer_.data() + at_, n);
    at_ += n;
    return n;
  }
  void clear() { size_ = at_ = 0; }

 private:
  std::array<std::uint8_t, kMaxRecord> buffer_{};
  std::size_t size_ = 0, at_ = 0;
};

// What is left until `deadline`, never negative, as ppoll() and nanosleep() take it.
inline timespec time_left(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::max(std::chrono::nanoseconds(0),
                             std::chrono::nanoseconds(deadline - std::chrono::steady_clock::now()));
  return {static_cast<time_t>(left.count() / 1'000'000'000),
          static_cast<long>(left.count() % 1'000'000'000)};
}

}  // namespace mavi::serial::socket_line
