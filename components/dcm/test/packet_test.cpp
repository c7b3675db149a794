// Encoding checked byte for byte against the example packets of the ROBOTIS e-Manual
// (Protocol 2.0, "Instruction Details"), and the stuffing rule against hand-made cases.
#include <gtest/gtest.h>

#include "mavi/dcm/decoder.hpp"
#include "mavi/dcm/packet.hpp"

namespace mavi::dcm {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes le32(std::uint32_t v) {
  Bytes b;
  put_le(b, v, 4);
  return b;
}

TEST(Packet, PingMatchesTheEManual) {
  EXPECT_EQ(encode(ping(1)), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
}

TEST(Packet, PingStatusMatchesTheEManual) {
  // Model number 1030 (0x0406), firmware 0x26.
  EXPECT_EQ(
      encode(make_status(1, 0, Bytes{0x06, 0x04, 0x26})),
      (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D}));
}

TEST(Packet, ReadMatchesTheEManual) {
  // Present Position (132), 4 bytes, from ID 1.
  EXPECT_EQ(encode(read(1, 132, 4)), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84,
                                            0x00, 0x04, 0x00, 0x1D, 0x15}));
}

TEST(Packet, WriteMatchesTheEManual) {
  // Goal Position (116) = 512 on ID 1.
  EXPECT_EQ(encode(write(1, 116, le32(512))),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00,
                   0x00, 0xCA, 0x89}));
}

TEST(Packet, WriteStatusMatchesTheEManual) {
  EXPECT_EQ(encode(make_status(1, 0, {})),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C}));
}

TEST(Packet, ActionFactoryResetAndRebootMatchTheEManual) {
  EXPECT_EQ(encode(action(1)), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x05, 0x02, 0xCE}));
  EXPECT_EQ(encode(factory_reset(1, 0x01)),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x06, 0x01, 0xA1, 0xE6}));
  EXPECT_EQ(encode(reboot(1)), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x08, 0x2F, 0x4E}));
}

TEST(Packet, SyncReadMatchesTheEManual) {
  const std::uint8_t ids[] = {1, 2};
  EXPECT_EQ(encode(sync_read(132, 4, ids)),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00, 0x01,
                   0x02, 0xCE, 0xFA}));
}

TEST(Packet, SyncWriteMatchesTheEManual) {
  const SyncWriteEntry entries[] = {{1, le32(150)}, {2, le32(170)}};
  EXPECT_EQ(encode(sync_write(116, 4, entries)),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00,
                   0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87}));
}

TEST(Packet, SyncWriteRejectsEntriesOfTheWrongLength) {
  const SyncWriteEntry entries[] = {{1, Bytes{1, 2}}};
  EXPECT_THROW(sync_write(116, 4, entries), std::invalid_argument);
}

TEST(Packet, BulkLayoutsAreIdAddressLength) {
  const BulkReadEntry reads[] = {{1, 144, 2}, {2, 146, 1}};
  const Packet br = bulk_read(reads);
  EXPECT_EQ(br.id, kBroadcastId);
  EXPECT_EQ(br.params, (Bytes{0x01, 0x90, 0x00, 0x02, 0x00, 0x02, 0x92, 0x00, 0x01, 0x00}));
  const BulkWriteEntry writes[] = {{1, 116, le32(1)}, {3, 64, Bytes{1}}};
  EXPECT_EQ(bulk_write(writes).params, (Bytes{0x01, 0x74, 0x00, 0x04, 0x00, 0x01, 0x00, 0x00, 0x00,
                                              0x03, 0x40, 0x00, 0x01, 0x00, 0x01}));
  EXPECT_EQ(clear_multi_turn(1).params, (Bytes{0x01, 0x44, 0x58, 0x4C, 0x22}));
}

TEST(Packet, StuffingAddsFdAfterEveryFfFfFdAndCountsItInLen) {
  const Packet p = write(1, 0x0000, Bytes{0xFF, 0xFF, 0xFD, 0xFF, 0xFF, 0xFD});
  const Bytes wire = encode(p);
  // INST 03, address 00 00, then the data with two stuffed FDs.
  const Bytes body(wire.begin() + 7, wire.end() - 2);
  EXPECT_EQ(body, (Bytes{0x03, 0x00, 0x00, 0xFF, 0xFF, 0xFD, 0xFD, 0xFF, 0xFF, 0xFD, 0xFD}));
  EXPECT_EQ(wire[5] | (wire[6] << 8), static_cast<int>(body.size() + 2));
  PacketDecoder decoder;
  decoder.feed(wire);
  ASSERT_EQ(decoder.ready(), 1u);
  EXPECT_EQ(*decoder.next(), p);
}

TEST(Packet, StatusCarriesTheHardwareAlertAndTheErrorNumber) {
  const auto s = parse_status(make_status(7, 0x80 | 4, Bytes{1, 2}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->id, 7);
  EXPECT_TRUE(s->hardware_alert);
  EXPECT_EQ(s->error, ErrorNumber::kDataRange);
  EXPECT_EQ(s->data, (Bytes{1, 2}));
  for (int e = 1; e <= 7; ++e) {
    EXPECT_EQ(
        static_cast<int>(parse_status(make_status(1, static_cast<std::uint8_t>(e), {}))->error), e);
    EXPECT_EQ(to_string(static_cast<ErrorNumber>(e)).find("error number"), std::string::npos)
        << "error " << e << " has a name";
  }
  EXPECT_FALSE(parse_status(ping(1)));
  EXPECT_FALSE(parse_status(Packet{1, 0x55, {}})) << "a status packet needs its ERROR byte";
}

TEST(Packet, OnlyPingSyncReadAndBulkReadAreAnsweredOnBroadcast) {
  EXPECT_TRUE(answered_on_broadcast(Instruction::kPing));
  EXPECT_TRUE(answered_on_broadcast(Instruction::kSyncRead));
  EXPECT_TRUE(answered_on_broadcast(Instruction::kBulkRead));
  EXPECT_FALSE(answered_on_broadcast(Instruction::kWrite));
  EXPECT_FALSE(answered_on_broadcast(Instruction::kSyncWrite));
}

TEST(Packet, LittleEndianFields) {
  Bytes b;
  put_le(b, 0x12345678, 4);
  EXPECT_EQ(b, (Bytes{0x78, 0x56, 0x34, 0x12}));
  EXPECT_EQ(get_le(b, 0, 4), 0x12345678u);
  EXPECT_EQ(get_le(b, 2, 2), 0x1234u);
  EXPECT_THROW(get_le(b, 3, 2), std::out_of_range);
}

}  // namespace
}  // namespace mavi::dcm
