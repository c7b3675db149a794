#pragma once
// A streaming decoder of Dynamixel Protocol 2.0 packets for a byte stream that may hold garbage,
// partial packets and corrupted bytes (a shared half-duplex bus, a flaky adapter).
//
// Resynchronization: a packet is only accepted whole, with a matching CRC and valid stuffing. When
// a candidate fails (bad LEN, bad CRC, bad stuffing), the decoder drops just its first header byte
// and searches again, so a good packet that starts inside the bad one — which is what a corrupted
// LEN looks like — is still found. It never reads outside its buffer: every index is checked
// against the bytes it holds, and a LEN beyond `max_packet_bytes` is rejected before waiting.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "mavi/dcm/packet.hpp"

namespace mavi::dcm {

class PacketDecoder {
 public:
  struct Stats {
    std::uint64_t packets = 0;
    std::uint64_t crc_errors = 0;
    std::uint64_t length_errors = 0;    // LEN too small, beyond the maximum, or never completed
    std::uint64_t stuffing_errors = 0;  // FF FF FD not followed by FD inside a packet
    std::uint64_t garbage_bytes = 0;    // bytes skipped while looking for a header
  };

  explicit PacketDecoder(std::size_t max_packet_bytes = 1024);

  void feed(std::span<const std::uint8_t> bytes);
  std::optional<Packet> next();  // the oldest decoded packet not yet taken
  // IDs of whole frames whose CRC failed, oldest first: a device answers such a frame addressed
  // to it with a CRC error status. The ID itself may be the corrupted byte. At most 64 are kept.
  std::optional<std::uint8_t> next_crc_failure();
  // To take packets and CRC failures in the order they arrived: how many good packets were decoded
  // before the oldest CRC failure not yet taken (compare with next_packet_index()).
  std::optional<std::uint64_t> next_crc_failure_position() const;
  std::uint64_t next_packet_index() const { return stats_.packets - ready_.size(); }
  std::size_t ready() const { return ready_.size(); }
  // After a read timeout: the packet being waited for will not complete (its LEN was probably
  // corrupted and claims bytes that never come), so give it up and decode what follows its first
  // byte — the good replies it was holding back. Returns the number of packets that became ready.
  std::size_t give_up_partial();
  // Forgets partial input altogether; decoded packets stay until taken.
  void discard_partial();
  const Stats& stats() const { return stats_; }

 private:
  void parse();
  // Destuffs body[0..n) into `packet`; false on invalid stuffing.
  static bool destuff(const std::uint8_t* body, std::size_t n, Packet& packet);

  const std::size_t max_packet_bytes_;
  std::vector<std::uint8_t> buffer_;
  std::size_t begin_ = 0;  // first byte not yet consumed
  std::deque<Packet> ready_;
  struct CrcFailure {
    std::uint8_t id;
    std::uint64_t position;  // good packets decoded before it
  };
  std::deque<CrcFailure> crc_failures_;
  Stats stats_;
};

}  // namespace mavi::dcm
