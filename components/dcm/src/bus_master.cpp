#include "mavi/dcm/bus_master.hpp"

#include <algorithm>

namespace mavi::dcm {

using Clock = std::chrono::steady_clock;

std::chrono::nanoseconds line_time(std::size_t bytes, std::uint32_t baud) {
  if (baud == 0) return std::chrono::nanoseconds(0);
  return std::chrono::nanoseconds(static_cast<std::int64_t>(bytes) * 10 * 1'000'000'000LL / baud);
}

void BusMaster::send(const Packet& instruction) {
  wire_.clear();
  encode_into(instruction, wire_);
  port_.write_all(wire_);
  stats_.bytes_sent += wire_.size();
  line_free_ = std::max(line_free_, Clock::now()) + line_time(wire_.size(), port_.baud());
}

std::vector<std::optional<Status>> BusMaster::transact(const Packet& instruction,
                                                       std::span<const std::uint8_t> expected,
                                                       std::chrono::microseconds timeout) {
  ++stats_.transactions;
  // A late reply to an earlier instruction must not be taken for this one's.
  port_.flush_input();
  decoder_.discard_partial();
  while (decoder_.next()) {
  }
  while (decoder_.next_crc_failure()) {
  }
  send(instruction);
  std::vector<std::optional<Status>> results(expected.size());
  faults_.assign(expected.size(), ReplyFault::kTimeout);
  std::size_t next = 0;  // index of the reply awaited
  auto deadline = line_free_ + timeout;
  std::uint8_t buffer[512];
  bool gave_up = false;
  while (next < expected.size()) {
    // Good replies and CRC failures, in the order they arrived. A reply that failed its CRC is
    // the reply of the device awaited (its ID may well be the corrupted byte).
    for (;;) {
      const auto failure = decoder_.next_crc_failure_position();
      const bool packet_ready = decoder_.ready() > 0;
      if (failure && (!packet_ready || *failure <= decoder_.next_packet_index())) {
        decoder_.next_crc_failure();
        if (next < expected.size()) {
          faults_[next] = ReplyFault::kCrc;
          ++stats_.crc_errors;
          ++next;
        }
        deadline = Clock::now() + timeout;
        continue;
      }
      if (!packet_ready) break;
      auto status = parse_status(*decoder_.next());
      if (!status) continue;  // an instruction echoed by a half-duplex adapter
      // Replies come in order; one from a later device means the ones before it are not coming.
      std::size_t k = next;
      while (k < expected.size() && expected[k] != status->id) ++k;
      if (k == expected.size()) {
        ++stats_.unexpected;
        continue;
      }
      stats_.timeouts += k - next;
      results[k] = std::move(*status);
      faults_[k] = ReplyFault::kNone;
      next = k + 1;
      deadline = Clock::now() + timeout;
      gave_up = false;
    }
    if (next >= expected.size()) break;
    const auto now = Clock::now();
    if (now >= deadline) {
      // A frame that will never complete may hold the remaining replies back: give it up once.
      if (!gave_up && decoder_.give_up_partial() > 0) {
        gave_up = true;
        continue;
      }
      stats_.timeouts += expected.size() - next;
      break;
    }
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    const std::size_t n = port_.read_some(buffer, std::max(left, std::chrono::microseconds(1)));
    stats_.bytes_received += n;
    decoder_.feed(std::span(buffer, n));
  }
  // The last reply has left the line by the time it was read.
  line_free_ = std::max(line_free_, Clock::now());
  return results;
}

ScanReport scan_bus(BusMaster& master, const BusLayout& layout, std::chrono::microseconds timeout) {
  ScanReport report;
  for (const DeviceSpec& d : layout.devices) {
    const std::uint8_t id[] = {d.id};
    const auto reply = master.transact(ping(d.id), id, timeout).front();
    if (!reply || reply->data.size() < 2) {
      report.missing.push_back(d.id);
    } else if (get_le(reply->data, 0, 2) != d.model->model_number) {
      report.wrong_model.push_back(d.id);
    } else {
      report.present.push_back(d.id);
    }
  }
  return report;
}

}  // namespace mavi::dcm
