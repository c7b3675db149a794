#include <gtest/gtest.h>

#include <random>

#include "mavi/dcm/crc16.hpp"
#include "mavi/dcm/decoder.hpp"

namespace mavi::dcm {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::vector<Packet> drain(PacketDecoder& d) {
  std::vector<Packet> out;
  while (auto p = d.next()) out.push_back(*p);
  return out;
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

const Packet kA = write(1, 116, Bytes{0, 2, 0, 0});
const Packet kB = make_status(2, 0, Bytes{0xA6, 0, 0, 0});
const Packet kC = ping(3);

TEST(PacketDecoder, DecodesPacketsFedOneByteAtATime) {
  PacketDecoder d;
  for (const std::uint8_t b : cat({encode(kA), encode(kB), encode(kC)})) d.feed(std::span(&b, 1));
  EXPECT_EQ(drain(d), (std::vector<Packet>{kA, kB, kC}));
  EXPECT_EQ(d.stats().packets, 3u);
  EXPECT_EQ(d.stats().garbage_bytes, 0u);
}

TEST(PacketDecoder, SkipsGarbageBeforeAndBetweenPackets) {
  PacketDecoder d;
  d.feed(
      cat({Bytes{0x00, 0xFF, 0x12, 0xFF, 0xFF}, encode(kA), Bytes{0xFD, 0x00, 0x42}, encode(kB)}));
  EXPECT_EQ(drain(d), (std::vector<Packet>{kA, kB}));
  EXPECT_EQ(d.stats().garbage_bytes, 8u);
}

TEST(PacketDecoder, ABadCrcLosesOnlyThatPacket) {
  Bytes bad = encode(kA);
  bad[9] ^= 0x01;  // a data bit flipped on the line
  PacketDecoder d;
  d.feed(cat({bad, encode(kB)}));
  EXPECT_EQ(drain(d), (std::vector<Packet>{kB}));
  EXPECT_EQ(d.stats().crc_errors, 1u);
  EXPECT_EQ(d.next_crc_failure(), std::optional<std::uint8_t>(kA.id));
  EXPECT_FALSE(d.next_crc_failure());
}

TEST(PacketDecoder, ACorruptedLenDoesNotSwallowTheNextPackets) {
  // LEN of the first packet grown so that it would cover the next packet: once enough bytes are
  // in, its CRC fails and the decoder finds B and C inside what it had taken for A.
  Bytes bad = encode(kA);
  bad[5] = 0x14;
  PacketDecoder d;
  d.feed(cat({bad, encode(kB), encode(kC)}));
  EXPECT_EQ(drain(d), (std::vector<Packet>{kB, kC}));
  EXPECT_EQ(d.stats().crc_errors, 1u);
}

TEST(PacketDecoder, GivingUpOnAPacketThatNeverCompletesReleasesTheOnesBehindIt) {
  // A LEN corrupted to 900 holds back the two replies behind it until 900 bytes arrive, which on a
  // quiet bus is never: after its read timeout the DCM gives the candidate up.
  Bytes bad = encode(kA);
  bad[5] = 0x84;
  bad[6] = 0x03;
  PacketDecoder d(1024);
  d.feed(cat({bad, encode(kB), encode(kC)}));
  EXPECT_EQ(d.ready(), 0u);
  EXPECT_EQ(d.give_up_partial(), 2u);
  EXPECT_EQ(drain(d), (std::vector<Packet>{kB, kC}));
  EXPECT_EQ(d.give_up_partial(), 0u) << "nothing left to give up";
}

TEST(PacketDecoder, WaitsForAPartialPacket) {
  const Bytes wire = encode(kB);
  PacketDecoder d;
  d.feed(std::span(wire.data(), 9));
  EXPECT_EQ(d.ready(), 0u);
  d.feed(std::span(wire.data() + 9, wire.size() - 9));
  EXPECT_EQ(drain(d), (std::vector<Packet>{kB}));
}

TEST(PacketDecoder, ImpossibleLengthsAreRejectedWithoutWaiting) {
  PacketDecoder d(64);
  d.feed(cat({Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x02, 0x00}, encode(kC)}));  // LEN 2 < INST + CRC
  d.feed(cat({Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0xFF, 0xFF}, encode(kA)}));  // LEN 65535 > 64
  EXPECT_EQ(drain(d), (std::vector<Packet>{kC, kA}));
  EXPECT_EQ(d.stats().length_errors, 2u);
}

TEST(PacketDecoder, RejectsAnUnstuffedHeaderPatternEvenWithAValidCrc) {
  // FF FF FD followed by 0x01 inside the body: no conforming sender produces this.
  Bytes raw = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x03, 0x00, 0xFF, 0xFF, 0xFD, 0x01};
  const std::uint16_t crc = crc16(raw);
  raw.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  raw.push_back(static_cast<std::uint8_t>(crc >> 8));
  PacketDecoder d;
  d.feed(cat({raw, encode(kC)}));
  EXPECT_EQ(drain(d), (std::vector<Packet>{kC}));
  EXPECT_EQ(d.stats().stuffing_errors, 1u);
}

TEST(PacketDecoder, RecoversEveryIntactPacketFromANoisyStream) {
  // Seeded: random packets (with stuffing-prone data), random garbage between them, 1 % of the
  // packets with one corrupted byte. Every intact packet must come out, and nothing else.
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  Bytes stream;
  std::vector<Packet> intact;
  for (int i = 0; i < 2000; ++i) {
    Bytes data(static_cast<std::size_t>(rng() % 40));
    for (auto& b : data) b = (rng() % 4 == 0) ? 0xFF : static_cast<std::uint8_t>(byte(rng));
    const Packet p = write(static_cast<std::uint8_t>(rng() % 253),
                           static_cast<std::uint16_t>(rng() % 700), data);
    Bytes wire = encode(p);
    if (rng() % 100 == 0) {
      wire[4 + rng() % (wire.size() - 4)] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    } else {
      intact.push_back(p);
    }
    stream.insert(stream.end(), wire.begin(), wire.end());
    for (int g = static_cast<int>(rng() % 4); g > 0; --g)
      stream.push_back(static_cast<std::uint8_t>(byte(rng)));
  }
  PacketDecoder d;
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 100, stream.size() - i);
    d.feed(std::span(stream.data() + i, n));
    i += n;
  }
  EXPECT_EQ(drain(d), intact);
}

}  // namespace
}  // namespace mavi::dcm
