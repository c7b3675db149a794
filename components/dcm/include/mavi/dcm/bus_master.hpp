#pragma once
// The master side of the bus: send an instruction, collect the replies of the devices expected to
// answer, in order, each within a timeout. Replies that fail their CRC, come from a device not
// asked, or never come are counted; the caller gets "no data" for that device, never stale data.
//
// Line time: bytes written to the adapter leave at the baud rate, 10 bits each (8N1), one packet
// after another. The master keeps the time at which its last byte will have left the line, so the
// wait for the first reply of a transaction starts there and not at the write() call, which
// returns as soon as the adapter buffered the bytes.
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mavi/dcm/bus_layout.hpp"
#include "mavi/dcm/decoder.hpp"
#include "mavi/serial/serial_port.hpp"

namespace mavi::dcm {

// Why an expected reply brought no data.
enum class ReplyFault : std::uint8_t { kNone, kTimeout, kCrc };

// The time `bytes` take on a line at `baud` with 8N1 framing.
std::chrono::nanoseconds line_time(std::size_t bytes, std::uint32_t baud);

class BusMaster {
 public:
  struct Stats {
    std::uint64_t transactions = 0;
    std::uint64_t timeouts = 0;    // expected replies that did not arrive in time
    std::uint64_t crc_errors = 0;  // expected replies that arrived corrupted
    std::uint64_t unexpected = 0;  // replies from IDs that were not asked
    std::uint64_t bytes_sent = 0;
    std::uint64_t bytes_received = 0;  // everything read, garbage included
  };

  explicit BusMaster(serial::SerialPort& port) : port_(port) {}

  // Sends `instruction`; no reply expected (Sync Write, broadcast writes).
  void send(const Packet& instruction);
  // Sends `instruction` and returns one entry per ID of `expected`, in that order: the device's
  // status, or nothing if it did not answer within `timeout` of the previous reply (the first:
  // of the instruction leaving the line), or its reply failed the CRC. last_faults() tells which.
  std::vector<std::optional<Status>> transact(const Packet& instruction,
                                              std::span<const std::uint8_t> expected,
                                              std::chrono::microseconds timeout);
  const std::vector<ReplyFault>& last_faults() const { return faults_; }

  const Stats& stats() const { return stats_; }
  const PacketDecoder::Stats& decoder_stats() const { return decoder_.stats(); }
  serial::SerialPort& port() { return port_; }

 private:
  serial::SerialPort& port_;
  PacketDecoder decoder_;
  Stats stats_;
  std::vector<std::uint8_t> wire_;
  std::vector<ReplyFault> faults_;
  std::chrono::steady_clock::time_point line_free_{};
};

// What a ping of every device of the layout found.
struct ScanReport {
  std::vector<std::uint8_t> present;
  std::vector<std::uint8_t> missing;
  std::vector<std::uint8_t> wrong_model;  // answered with another model number than the layout's
  bool complete() const { return missing.empty() && wrong_model.empty(); }
};

ScanReport scan_bus(BusMaster& master, const BusLayout& layout, std::chrono::microseconds timeout);

}  // namespace mavi::dcm
