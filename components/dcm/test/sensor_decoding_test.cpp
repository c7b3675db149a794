#include <gtest/gtest.h>

#include <cmath>

#include "mavi/dcm/packet.hpp"
#include "mavi/dcm/sensor_decoding.hpp"

namespace mavi::dcm {
namespace {

std::vector<std::uint8_t> imu_block(std::array<int, 4> q, std::array<int, 3> gyro,
                                    std::array<int, 3> acc, std::uint8_t calibration,
                                    std::uint16_t counter) {
  std::vector<std::uint8_t> b;
  for (int v : q) put_le(b, static_cast<std::uint16_t>(v), 2);
  for (int v : gyro) put_le(b, static_cast<std::uint16_t>(v), 2);
  for (int v : acc) put_le(b, static_cast<std::uint16_t>(v), 2);
  b.push_back(calibration);
  b.push_back(0);  // reserved byte 149
  put_le(b, counter, 2);
  return b;
}

TEST(SensorDecoding, AnImuAtRestAndLevelMeasuresGravityUpwards) {
  const auto r = decode_imu(imu_block({16384, 0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0xFF, 7));
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->orientation_wxyz[0], 1.0);
  EXPECT_NEAR(r->linear_acceleration[2], kGravity, 1e-12);
  EXPECT_NEAR(r->linear_acceleration[0], 0, 1e-12);
  EXPECT_EQ(r->sample_counter, 7);
  EXPECT_EQ(r->system_calibration(), 3);
}

TEST(SensorDecoding, BnoUnitsBecomeSi) {
  // Rolled 90° about x: q = (cos 45°, sin 45°, 0, 0); gravity then lies along the sensor's +y.
  const int c = static_cast<int>(std::lround(16384 * std::sqrt(0.5)));
  const auto r = decode_imu(imu_block({c, c, 0, 0}, {16, -32, 160}, {100, -250, 0}, 0x00, 65535));
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->angular_velocity[0], 1.0 * M_PI / 180, 1e-12);  // 16 / 16 °/s
  EXPECT_NEAR(r->angular_velocity[1], -2.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(r->angular_velocity[2], 10.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(r->linear_acceleration_without_gravity[0], 1.0, 1e-12);
  EXPECT_NEAR(r->linear_acceleration_without_gravity[1], -2.5, 1e-12);
  EXPECT_NEAR(r->linear_acceleration[1], -2.5 + kGravity, 1e-6);
  EXPECT_NEAR(r->linear_acceleration[2], 0.0, 1e-6);
  EXPECT_EQ(r->system_calibration(), 0);
}

TEST(SensorDecoding, AWrongBlockIsNoMeasurement) {
  EXPECT_FALSE(decode_imu(std::vector<std::uint8_t>(23)));
  EXPECT_FALSE(
      decode_imu(imu_block({0, 0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0, 0)));  // no fused orientation
  EXPECT_FALSE(decode_range(std::vector<std::uint8_t>(3)));
  EXPECT_FALSE(decode_force(std::vector<std::uint8_t>(20)));
}

TEST(SensorDecoding, UltrasonicZeroIsNoEcho) {
  std::vector<std::uint8_t> b;
  put_le(b, 0, 2);
  put_le(b, 3, 2);
  EXPECT_FALSE(decode_range(b)->echo);
  b.clear();
  put_le(b, 1234, 2);
  put_le(b, 4, 2);
  const auto r = decode_range(b);
  EXPECT_TRUE(r->echo);
  EXPECT_DOUBLE_EQ(r->range_m, 1.234);
  EXPECT_EQ(r->sample_counter, 4);
}

TEST(SensorDecoding, ForceChannelsAreSignedCentinewtons) {
  std::vector<std::uint8_t> b;
  for (int c = 0; c < 8; ++c) put_le(b, static_cast<std::uint16_t>(c == 3 ? -1500 : c * 100), 2);
  put_le(b, 9, 2);
  const auto r = decode_force(b);
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->force_n[3], -15.0);
  EXPECT_DOUBLE_EQ(r->force_n[7], 7.0);
  EXPECT_EQ(r->sample_counter, 9);
}

}  // namespace
}  // namespace mavi::dcm
