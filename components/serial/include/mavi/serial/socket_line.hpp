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
#include <array>
#include <cstddef>
#include <cstdint>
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

}  // namespace mavi::serial::socket_line
