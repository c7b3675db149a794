#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mavi/dcm/joint_conversion.hpp"

namespace mavi::dcm {
namespace {

// The shoulder's limits (as mavi.urdf's).
const JointLimits kShoulder{-2.5, 2.5, 2.0};

DeviceSpec rotary(int direction, double offset, double gear = 1.0) {
  DeviceSpec d;
  d.id = 6;
  d.model = &mx106();
  d.role = "shoulder";
  d.mode = OperatingMode::kPosition;
  d.direction = direction;
  d.offset = offset;
  d.gear_ratio = gear;
  return d;
}

TEST(JointConversion, RoundTripsPositionAndVelocity) {
  for (int direction : {1, -1}) {
    for (double gear : {1.0, 3.0}) {
      const JointConversion c(rotary(direction, -std::numbers::pi, gear), kShoulder);
      for (double q : {-2.0, -0.3, 0.0, 1.1, 2.4}) {
        const auto cmd = c.position_command(q);
        ASSERT_TRUE(cmd);
        EXPECT_FALSE(cmd->clamped);
        EXPECT_NEAR(c.position(cmd->raw), q, std::numbers::pi / 2048 / gear);  // within a count
      }
      for (double v : {-1.5, 0.0, 0.7}) {
        const auto cmd = c.velocity_command(v);
        EXPECT_NEAR(c.velocity(cmd->raw), v, 0.024 / gear);  // within one 0.229 rpm unit
      }
    }
  }
}

TEST(JointConversion, EncoderCentreIsJointZeroWithAMinusPiOffset) {
  const JointConversion c(rotary(1, -std::numbers::pi), kShoulder);
  EXPECT_NEAR(c.position(2048), 0.0, 1e-12);
  EXPECT_EQ(c.position_command(0.0)->raw, 2048);
  const JointConversion mirrored(rotary(-1, std::numbers::pi), kShoulder);
  EXPECT_NEAR(mirrored.position(2048), 0.0, 1e-12);
  EXPECT_EQ(mirrored.position_command(0.1)->raw,
            2048 - std::llround(0.1 * 4096 / (2 * std::numbers::pi)));
}

TEST(JointConversion, TheLiftIsLinear) {
  DeviceSpec lift = rotary(1, 0.0);
  lift.role = "lift";
  lift.lead_m_per_rev = 0.008;
  const JointConversion c(lift, {0.0, 0.6, 0.007});
  EXPECT_NEAR(c.position(4096), 0.008, 1e-12) << "one turn lifts one lead";
  EXPECT_EQ(c.position_command(0.4)->raw, 204800);
}

TEST(JointConversion, NonFiniteCommandsAreRejectedAndOutOfRangeOnesClamped) {
  const JointConversion c(rotary(1, -std::numbers::pi), kShoulder);
  EXPECT_FALSE(c.position_command(std::nan("")));
  EXPECT_FALSE(c.position_command(INFINITY));
  EXPECT_FALSE(c.velocity_command(-INFINITY));
  const auto far = c.position_command(3.0);
  ASSERT_TRUE(far);
  EXPECT_TRUE(far->clamped);
  EXPECT_NEAR(c.position(far->raw), 2.5, 0.002);
  EXPECT_NE(far->problem.find("shoulder"), std::string::npos);
  const auto fast = c.velocity_command(-9.0);
  EXPECT_TRUE(fast->clamped);
  EXPECT_NEAR(c.velocity(fast->raw), -2.0, 0.03);
}

TEST(JointConversion, WithoutLimitsNothingIsClamped) {
  // A continuous joint (a wheel) has no position limits; no velocity limit: the servo's own.
  const JointConversion c(rotary(1, 0.0), JointLimits{});
  const auto far = c.position_command(100.0);
  EXPECT_FALSE(far->clamped);
  EXPECT_NEAR(c.position(far->raw), 100.0, 0.002);
  EXPECT_FALSE(c.velocity_command(-9.0)->clamped);
}

TEST(JointConversion, SensorsHaveNoJoint) {
  DeviceSpec imu;
  imu.role = "body_imu";
  imu.model = &imu_module();
  EXPECT_THROW((JointConversion{imu, JointLimits{}}), std::invalid_argument);
}

}  // namespace
}  // namespace mavi::dcm
