#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mavi/locomotion/mecanum_kinematics.hpp"

namespace mavi::locomotion {
namespace {

const MecanumGeometry kMavi{0.076, 0.225, 0.215};

TEST(MecanumKinematics, ForwardOfInverseIsTheIdentityOverRandomTwists) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> v(-1.0, 1.0), w(-2.0, 2.0);
  for (int i = 0; i < 10000; ++i) {
    const Twist2D t{v(rng), v(rng), w(rng)};
    const Twist2D back = forward_kinematics(kMavi, inverse_kinematics(kMavi, t));
    ASSERT_NEAR(back.vx, t.vx, 1e-12);
    ASSERT_NEAR(back.vy, t.vy, 1e-12);
    ASSERT_NEAR(back.wz, t.wz, 1e-12);
  }
}

TEST(MecanumKinematics, InverseOfForwardIsTheIdentityOnConsistentWheels) {
  // Consistent wheel speeds (a rigid base): ω_FL + ω_FR = ω_RL + ω_RR.
  const WheelSpeeds w{1.0, 3.0, 2.5, 1.5};
  const WheelSpeeds back = inverse_kinematics(kMavi, forward_kinematics(kMavi, w));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], w[i], 1e-12);
}

TEST(MecanumKinematics, ThreeWheelsGiveTheTwistWhicheverIsMissing) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> v(-1.0, 1.0), w(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const Twist2D t{v(rng), v(rng), w(rng)};
    const WheelSpeeds wheels = inverse_kinematics(kMavi, t);
    for (int missing = 0; missing < 4; ++missing) {
      WheelSpeeds lost = wheels;
      lost[static_cast<std::size_t>(missing)] = 1e3;  // what was read must not matter
      const Twist2D back = forward_kinematics(kMavi, complete_from_three(lost, missing));
      ASSERT_NEAR(back.vx, t.vx, 1e-9) << missing;
      ASSERT_NEAR(back.vy, t.vy, 1e-9) << missing;
      ASSERT_NEAR(back.wz, t.wz, 1e-9) << missing;
    }
  }
}

TEST(MecanumKinematics, TheBasicMotionsHaveTheExpectedWheelSigns) {
  const WheelSpeeds forward = inverse_kinematics(kMavi, {0.3, 0, 0});
  for (double x : forward) EXPECT_GT(x, 0);
  const WheelSpeeds left = inverse_kinematics(kMavi, {0, 0.3, 0});  // strafe left
  EXPECT_LT(left[0], 0);
  EXPECT_GT(left[1], 0);
  EXPECT_GT(left[2], 0);
  EXPECT_LT(left[3], 0);
  const WheelSpeeds ccw = inverse_kinematics(kMavi, {0, 0, 1.0});  // turn left on the spot
  EXPECT_LT(ccw[0], 0);
  EXPECT_GT(ccw[1], 0);
  EXPECT_LT(ccw[2], 0);
  EXPECT_GT(ccw[3], 0);
  EXPECT_NEAR(ccw[1], (0.225 + 0.215) / 0.076, 1e-12);
}

TEST(MecanumKinematics, InconsistentWheelsGiveTheLeastSquaresTwist) {
  // One wheel off by δ: the twist moves by δ·r/4 on each axis that wheel drives (± per its sign).
  const WheelSpeeds w{1.0 + 0.4, 1.0, 1.0, 1.0};
  const Twist2D t = forward_kinematics(kMavi, w);
  EXPECT_NEAR(t.vx, 0.076 * (1.0 + 0.1), 1e-12);
  EXPECT_NEAR(t.vy, -0.076 * 0.1, 1e-12);
  EXPECT_NEAR(t.wz, -0.076 * 0.1 / 0.44, 1e-12);
}

TEST(MecanumKinematics, SaturationScalesAllWheelsAndKeepsTheDirection) {
  const Twist2D t{1.0, 0.6, 1.5};
  WheelSpeeds w = inverse_kinematics(kMavi, t);
  const double factor = saturate(w, 5.0);
  EXPECT_LT(factor, 1.0);
  double largest = 0;
  for (double x : w) largest = std::max(largest, std::fabs(x));
  EXPECT_NEAR(largest, 5.0, 1e-12);
  const Twist2D s = forward_kinematics(kMavi, w);
  EXPECT_NEAR(s.vx / t.vx, factor, 1e-12);
  EXPECT_NEAR(s.vy / t.vy, factor, 1e-12);
  EXPECT_NEAR(s.wz / t.wz, factor, 1e-12);
  WheelSpeeds slow = inverse_kinematics(kMavi, {0.1, 0, 0});
  EXPECT_EQ(saturate(slow, 5.0), 1.0);
}

}  // namespace
}  // namespace mavi::locomotion
