#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mavi/manipulator/tool_frame.hpp"

namespace mavi::manipulator {
namespace {

TEST(ToolFrame, PoseToQuaternionAndBackIsTheIdentity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ArmMount mount{0.12, -0.05, 0.10, 0.3};
  for (int i = 0; i < 10000; ++i) {
    const ArmPose p{u(rng), u(rng), u(rng), 1.5 * u(rng), M_PI * u(rng), 3.1 * u(rng)};
    Vec3 position;
    Eigen::Quaterniond q;
    base_from_arm_pose(mount, p, position, q);
    const auto back = arm_pose_from_base(mount, position, q);
    ASSERT_TRUE(back);
    ASSERT_NEAR(back->x, p.x, 1e-12);
    ASSERT_NEAR(back->z, p.z, 1e-12);
    ASSERT_NEAR(back->pitch, p.pitch, 1e-9);
    ASSERT_NEAR(wrap_angle(back->yaw - p.yaw), 0, 1e-9);
    ASSERT_NEAR(wrap_angle(back->roll - p.roll), 0, 1e-9);
  }
}

TEST(ToolFrame, TheToolAxisPointsAlongYawAndUpWithPitch) {
  // Pitch 30° up, yaw 90°: the tool's x axis, R·(1,0,0), is (0, cos 30°, sin 30°).
  Vec3 position;
  Eigen::Quaterniond q;
  base_from_arm_pose({0, 0, 0, 0}, {0, 0, 0, M_PI / 6, M_PI / 2, 0}, position, q);
  const double x = 1 - 2 * (q.y() * q.y() + q.z() * q.z()), y = 2 * (q.x() * q.y() + q.w() * q.z()),
               z = 2 * (q.x() * q.z() - q.w() * q.y());
  EXPECT_NEAR(x, 0.0, 1e-12);
  EXPECT_NEAR(y, std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(z, 0.5, 1e-12);
}

TEST(ToolFrame, BadQuaternionsAreRefused) {
  EXPECT_FALSE(arm_pose_from_base({}, {0, 0, 0}, {0, 0, 0, 0}));
  EXPECT_FALSE(arm_pose_from_base({}, {0, 0, 0}, {2, 0, 0, 0}));
  EXPECT_FALSE(arm_pose_from_base({}, {std::nan(""), 0, 0}, {1, 0, 0, 0}));
  EXPECT_TRUE(arm_pose_from_base({}, {0, 0, 0}, {1.0001, 0, 0, 0}));
}

TEST(ToolFrame, AngleRatesMatchTheOrientationsDerivative) {
  // Turn the pose by a small rotation ω·dt (applied in the fixed frame) and read the angles back.
  const ArmPose p{0, 0, 0, 0.4, 0.7, -0.3};
  const Vec3 w{0.3, -0.2, 0.5};
  const auto rates = angle_rates(p, w);
  ASSERT_TRUE(rates);
  Vec3 position;
  Eigen::Quaterniond q;
  base_from_arm_pose({0, 0, 0, 0}, p, position, q);
  const double dt = 1e-6, n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double h = std::sin(n * dt / 2) / n;
  const Eigen::Quaterniond d{std::cos(n * dt / 2), w[0] * h, w[1] * h, w[2] * h};
  const Eigen::Quaterniond turned = d * q;
  const auto after = arm_pose_from_base({0, 0, 0, 0}, position, turned);
  ASSERT_TRUE(after);
  EXPECT_NEAR((after->pitch - p.pitch) / dt, rates->pitch, 1e-4);
  EXPECT_NEAR((after->yaw - p.yaw) / dt, rates->yaw, 1e-4);
  EXPECT_NEAR((after->roll - p.roll) / dt, rates->roll, 1e-4);
  EXPECT_FALSE(angle_rates({0, 0, 0, M_PI / 2, 0, 0}, w));
}

}  // namespace
}  // namespace mavi::manipulator
