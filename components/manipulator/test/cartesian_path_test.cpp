#include <gtest/gtest.h>

#include <cmath>

#include "mavi/manipulator/cartesian_path.hpp"

namespace mavi::manipulator {
namespace {

const ArmGeometry kArm;
const JointLimits kLimits;
const JointMotionLimits kMotion;

void expect_on_the_line_within_limits(const JointVector& start, const ArmPose& goal,
                                      double acceleration_margin = 1.5) {
  const ArmPose from = forward_kinematics(kArm, start);
  const PlanResult r = plan_straight_line(kArm, kLimits, kMotion, start, goal);
  ASSERT_TRUE(r.ok()) << r.detail;
  const CartesianPlan& plan = *r.plan;
  ASSERT_GT(plan.duration, 0);
  // Sampled at the controller's 100 Hz: on the line within 0.5 mm (the joints are interpolated
  // between samples 5 mm apart, which cuts a corner where they turn fast), joints within their
  // limits.
  const double lx = goal.x - from.x, ly = goal.y - from.y, lz = goal.z - from.z,
               len = std::sqrt(lx * lx + ly * ly + lz * lz);
  JointVector previous = plan.at(0);
  double previous_speed[6] = {};
  for (double t = 0.01; t <= plan.duration + 1e-9; t += 0.01) {
    const JointVector q = plan.at(t);
    const ArmPose p = forward_kinematics(kArm, q);
    const double px = p.x - from.x, py = p.y - from.y, pz = p.z - from.z;
    const double along = (px * lx + py * ly + pz * lz) / len;
    const double off = std::sqrt(std::max(0.0, px * px + py * py + pz * pz - along * along));
    ASSERT_LT(off, 5e-4) << "t = " << t;
    for (int j = 0; j < 6; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double speed = (q[k] - previous[k]) / 0.01;
      ASSERT_LE(std::fabs(speed), kMotion.max_velocity[k] * 1.02)
          << "joint " << j << " at t = " << t;
      ASSERT_LE(std::fabs(speed - previous_speed[j]) / 0.01,
                kMotion.max_acceleration[k] * acceleration_margin)
          << "joint " << j << " at t = " << t;
      previous_speed[j] = speed;
    }
    previous = q;
  }
  const ArmPose end = forward_kinematics(kArm, plan.at(plan.duration));
  EXPECT_NEAR(end.x, goal.x, 1e-9);
  EXPECT_NEAR(end.y, goal.y, 1e-9);
  EXPECT_NEAR(end.z, goal.z, 1e-9);
}

TEST(CartesianPath, TheToolFollowsTheStraightLineWithinTheJointLimits) {
  const JointVector start{0.3, 0.4, 1.0, -0.5, 0.2, 0.1};
  const ArmPose from = forward_kinematics(kArm, start);
  expect_on_the_line_within_limits(
      start, {from.x + 0.10, from.y - 0.12, from.z + 0.05, 0.0, from.yaw + 0.3, 0.0});
}

TEST(CartesianPath, OutOfTheStretchedArmItSlowsOnlyWhereThePathNeedsIt) {
  // From the stretched arm (θ2 = 0, a singularity: the elbow must bend fast for the first
  // millimetres), inwards and sideways.
  const JointVector start{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const ArmPose from = forward_kinematics(kArm, start);
  const ArmPose goal{from.x - 0.44, from.y - 0.25, from.z, 0.0, 0.0, 0.0};
  // Out of the singularity the elbow's angle grows as √s, so its rate of change along the path is
  // unbounded at the start; the samples' finite differences leave 20 ms blips of up to 2.3 times
  // the acceleration limit there (the servos' own 50 ms response smooths them).
  expect_on_the_line_within_limits(start, goal, 2.5);
  const PlanResult r = plan_straight_line(kArm, kLimits, kMotion, start, goal);
  // One cap for the whole line (the worst sample's) would take far longer than the 0.5 m / few s
  // the joints allow away from the start.
  EXPECT_LT(r.plan->duration, 8.0);
}

TEST(CartesianPath, TheRollGoesTheWayItsJointCanAcrossTheBackOfItsRange) {
  // From roll 3.0 to −3.0: 0.28 rad the short way, through the stop at ±3.1; the joint turns back.
  const JointVector start{0.3, 0.4, 1.0, -0.5, 0.2, 3.0};
  ArmPose goal = forward_kinematics(kArm, start);
  goal.roll = -3.0;
  const PlanResult r = plan_straight_line(kArm, kLimits, kMotion, start, goal);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_NEAR(r.plan->at(r.plan->duration)[5], -3.0, 1e-9);
  for (const JointVector& q : r.plan->samples) EXPECT_LE(std::fabs(q[5]), 3.1);
}

TEST(CartesianPath, AJointMoveKeepsEveryJointWithinItsLimits) {
  const JointVector start{0.1, 0.4, 1.0, -0.5, 0.2, 0.1}, goal{0.12, -0.6, 1.5, 0.5, -0.3, 1.0};
  const PlanResult r = plan_joint_move(kLimits, kMotion, start, goal);
  ASSERT_TRUE(r.ok());
  JointVector previous = r.plan->at(0);
  for (double t = 0.01; t <= r.plan->duration + 1e-9; t += 0.01) {
    const JointVector q = r.plan->at(t);
    for (std::size_t j = 0; j < 6; ++j)
      ASSERT_LE(std::fabs(q[j] - previous[j]) / 0.01, kMotion.max_velocity[j] * 1.02) << j;
    previous = q;
  }
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(r.plan->at(r.plan->duration)[j], goal[j], 1e-12);
  EXPECT_EQ(plan_joint_move(kLimits, kMotion, start, {0.1, 3.0, 0, 0, 0, 0}).error,
            IkError::kJointLimit);
}

TEST(CartesianPath, AGoalThatCannotBeReachedFailsBeforeAnythingMoves) {
  const JointVector start{0.3, 0.4, 1.0, -0.5, 0.2, 0.1};
  const PlanResult far =
      plan_straight_line(kArm, kLimits, kMotion, start, {2.0, 0.0, 0.8, 0, 0, 0});
  EXPECT_FALSE(far.ok());
  EXPECT_EQ(far.error, IkError::kOutOfReach);
  EXPECT_NE(far.detail.find("% of the line"), std::string::npos);
  const PlanResult nan =
      plan_straight_line(kArm, kLimits, kMotion, start, {std::nan(""), 0, 0.8, 0, 0, 0});
  EXPECT_EQ(nan.error, IkError::kNotFinite);
}

}  // namespace
}  // namespace mavi::manipulator
