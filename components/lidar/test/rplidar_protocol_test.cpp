#include <gtest/gtest.h>

#include <random>

#include "mavi/lidar/rplidar_protocol.hpp"

namespace mavi::lidar {
namespace {

TEST(RplidarProtocol, RequestsAsTheProtocolDocumentWritesThem) {
  EXPECT_EQ(encode_request(0x20), (std::vector<std::uint8_t>{0xA5, 0x20}));  // SCAN
  EXPECT_EQ(encode_request(0x25), (std::vector<std::uint8_t>{0xA5, 0x25}));  // STOP
  // A command with a payload: EXPRESS_SCAN (0x82) with 5 zero bytes, checksum = XOR of all before.
  const std::uint8_t payload[5] = {0, 0, 0, 0, 0};
  EXPECT_EQ(encode_request(0x82, payload),
            (std::vector<std::uint8_t>{0xA5, 0x82, 0x05, 0, 0, 0, 0, 0, 0x22}));
}

TEST(RplidarProtocol, TheDeviceSideFindsRequestsInNoise) {
  RequestDecoder d;
  const std::uint8_t payload[2] = {1, 2};
  auto with_payload = encode_request(0x90, payload);
  with_payload.back() ^= 0xFF;  // a bad checksum: skipped
  std::vector<std::uint8_t> stream{0x00, 0x13};
  for (auto b : encode_request(0x52)) stream.push_back(b);
  stream.insert(stream.end(), with_payload.begin(), with_payload.end());
  for (auto b : encode_request(0x20)) stream.push_back(b);
  d.feed(stream);
  ASSERT_EQ(d.next()->command, 0x52);
  // The corrupted request is dropped byte by byte; what its bytes hide must not become a request.
  std::vector<std::uint8_t> commands;
  while (auto r = d.next()) commands.push_back(r->command);
  ASSERT_FALSE(commands.empty());
  EXPECT_EQ(commands.back(), 0x20);
  EXPECT_GT(d.skipped_bytes(), 2u);
}

TEST(RplidarProtocol, DescriptorsOfTheResponses) {
  const auto scan = encode_descriptor({5, 1, kTypeScan});
  EXPECT_EQ(std::vector<std::uint8_t>(scan.begin(), scan.end()),
            (std::vector<std::uint8_t>{0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81}));
  const auto info = encode_descriptor({20, 0, kTypeInfo});
  EXPECT_EQ(std::vector<std::uint8_t>(info.begin(), info.end()),
            (std::vector<std::uint8_t>{0xA5, 0x5A, 0x14, 0x00, 0x00, 0x00, 0x04}));
  const auto d = decode_descriptor(scan);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->length, 5u);
  EXPECT_EQ(d->mode, 1);
  EXPECT_EQ(d->type, kTypeScan);
  const std::array<std::uint8_t, 7> not_one{0xA5, 0x5B, 0, 0, 0, 0, 0};
  EXPECT_FALSE(decode_descriptor(not_one));
}

TEST(RplidarProtocol, SamplesRoundTripAndCarryTheirChecks) {
  const Sample s{true, 47, static_cast<std::uint16_t>(123.5 * 64),
                 static_cast<std::uint16_t>(2500 * 4)};
  const auto bytes = encode_sample(s);
  EXPECT_EQ(bytes[0] & 0x03, 0x01);  // S = 1, !S = 0
  EXPECT_EQ(bytes[1] & 0x01, 0x01);  // C = 1
  const auto back = decode_sample(bytes);
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->start);
  EXPECT_EQ(back->quality, 47);
  EXPECT_DOUBLE_EQ(back->angle_deg(), 123.5);
  EXPECT_DOUBLE_EQ(back->distance_m(), 2.5);
  auto bad = bytes;
  bad[1] &= 0xFE;  // check bit cleared
  EXPECT_FALSE(decode_sample(bad));
  bad = bytes;
  bad[0] |= 0x03;  // S and !S both set
  EXPECT_FALSE(decode_sample(bad));
}

TEST(RplidarProtocol, TheSampleStreamRealignsAfterGarbage) {
  SampleStream stream;
  std::vector<std::uint8_t> bytes{0x07, 0x00};  // two stray bytes
  for (int i = 0; i < 10; ++i) {
    const auto b = encode_sample({false, 40, static_cast<std::uint16_t>((10 + i) * 64), 4000});
    bytes.insert(bytes.end(), b.begin(), b.end());
  }
  stream.feed(bytes);
  std::vector<double> angles;
  while (auto s = stream.next()) angles.push_back(s->angle_deg());
  ASSERT_GE(angles.size(), 9u);
  EXPECT_DOUBLE_EQ(angles.back(), 19.0);
  EXPECT_GT(stream.rejected_bytes(), 0u);
}

TEST(RplidarProtocol, InfoHealthAndSampleRateRoundTrip) {
  DeviceInfo info{0x2C, 29, 1, 6, {}};
  info.serial[15] = 0xAB;
  const auto i = decode_info(encode(info));
  ASSERT_TRUE(i);
  EXPECT_EQ(i->model, 0x2C);
  EXPECT_EQ(i->serial_hex().substr(30), "AB");
  EXPECT_EQ(decode_health(encode(Health{2, 0x8001}))->error_code, 0x8001);
  EXPECT_FALSE(decode_health(std::vector<std::uint8_t>{7, 0, 0}));  // no such status
  EXPECT_EQ(decode_sample_rate(encode(SampleRate{500, 250}))->standard_us, 500);
  EXPECT_FALSE(decode_info(std::vector<std::uint8_t>(19)));
}

}  // namespace
}  // namespace mavi::lidar
