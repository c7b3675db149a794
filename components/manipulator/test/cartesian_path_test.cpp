#include <gtest/gtest.h>

#include <cmath>

#include "mavi/manipulator/cartesian_path.hpp"

namespace mavi::manipulator {
namespace {

const ArmGeometry kArm;
const JointLimits kLimits;
const JointMotionLimits kMotion;

TEST(CartesianPath, TheToolFollowsTheStraightLineWithinTheJointLimits) {
  const JointVector start{0.3, 0.4, 1.0, -0.5, 0.2, 0.1};
  const ArmPose from = forward_kinematics(kArm, start);
  const ArmPose goal{from.x + 0.10, from.y - 0.12, from.z + 0.05, 0.0, from.yaw + 0.3, 0.0};
  const PlanResult r = plan_straight_line(kArm, kLimits, kMotion, start, goal);
  ASSERT_TRUE(r.ok()) << r.detail;
  const CartesianPlan& plan = *r.plan;
  ASSERT_GT(plan.duration, 0);
  // Sampled at the controller's 100 Hz: on the line within 0.1 mm, joints within their limits.
  const double lx = goal.x - from.x, ly = goal.y - from.y, lz = goal.z - from.z, len = std::sqrt(lx * lx + ly * ly + lz * lz);
  JointVector previous = plan.at(0);
  double previous_speed[6] = {};
  for (double t = 0.01; t <= plan.duration + 1e-9; t += 0.01) {
    const JointVector q = plan.at(t);
    const ArmPose p = forward_kinematics(kArm, q);
    const double px = p.x - from.x, py = p.y - from.y, pz = p.z - from.z;
    const double along = (px * lx + py * ly + pz * lz) / len;
    const double off = std::sqrt(std::max(0.0, px * px + py * py + pz * pz - along * along));
    ASSERT_LT(off, 1e-4) << "t = " << t;
    for (int j = 0; j < 6; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double speed = (q[k] - previous[k]) / 0.01;
      ASSERT_LE(std::fabs(speed), kMotion.max_velocity[k] * 1.02) << "joint " << j << " at t = " << t;
      ASSERT_LE(std::fabs(speed - previous_speed[j]) / 0.01, kMotion.max_acceleration[k] * 1.5) << "joint " << j << " at t = " << t;
      previous_speed[j] = speed;
    }
    previous = q;
  }
  const ArmPose end = forward_kinematics(kArm, plan.at(plan.duration));
  EXPECT_NEAR(end.x, goal.x, 1e-9);
  EXPECT_NEAR(end.y, goal.y, 1e-9);
  EXPECT_NEAR(end.z, goal.z, 1e-9);
}

TEST(CartesianPath, AGoalThatCannotBeReachedFailsBeforeAnythingMoves) {
  const JointVector start{0.3, 0.4, 1.0, -0.5, 0.2, 0.1};
  const PlanResult far = plan_straight_line(kArm, kLimits, kMotion, start, {2.0, 0.0, 0.8, 0, 0, 0});
  EXPECT_FALSE(far.ok());
  EXPECT_EQ(far.error, IkError::kOutOfReach);
  EXPECT_NE(far.detail.find("% of the line"), std::string::npos);
  const PlanResult nan = plan_straight_line(kArm, kLimits, kMotion, start, {std::nan(""), 0, 0.8, 0, 0, 0});
  EXPECT_EQ(nan.error, IkError::kNotFinite);
}

}  // namespace
}  // namespace mavi::manipulator
