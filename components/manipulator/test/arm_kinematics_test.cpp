#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mavi/manipulator/arm_kinematics.hpp"
#include "mavi/manipulator/numeric_ik.hpp"

namespace mavi::manipulator {
namespace {

const ArmGeometry kArm;
const JointLimits kLimits;

JointVector random_joints(std::mt19937& rng) {
  JointVector q;
  for (int j = 0; j < 6; ++j) {
    std::uniform_real_distribution<double> d(kLimits.lower[static_cast<std::size_t>(j)],
                                             kLimits.upper[static_cast<std::size_t>(j)]);
    q[static_cast<std::size_t>(j)] = d(rng);
  }
  return q;
}

void expect_same_pose(const ArmPose& a, const ArmPose& b) {
  ASSERT_NEAR(a.x, b.x, 1e-9);
  ASSERT_NEAR(a.y, b.y, 1e-9);
  ASSERT_NEAR(a.z, b.z, 1e-9);
  ASSERT_NEAR(wrap_angle(a.pitch - b.pitch), 0, 1e-9);
  ASSERT_NEAR(wrap_angle(a.yaw - b.yaw), 0, 1e-9);
  ASSERT_NEAR(wrap_angle(a.roll - b.roll), 0, 1e-9);
}

TEST(ArmKinematics, ForwardOfInverseIsThePoseOverRandomReachablePosesOnBothBranches) {
  std::mt19937 rng(1);
  int solved[2] = {0, 0};
  for (int i = 0; i < 100000; ++i) {
    const ArmPose p = forward_kinematics(kArm, random_joints(rng));  // reachable by construction
    for (Branch b : {Branch::kElbowPositive, Branch::kElbowNegative}) {
      const IkResult r = inverse_kinematics(kArm, kLimits, p, b);
      if (!r.ok()) {
        ASSERT_NE(r.error, IkError::kNotFinite);  // the other branch may pass a joint limit
        continue;
      }
      ++solved[b == Branch::kElbowPositive ? 0 : 1];
      for (double v : *r.joints) ASSERT_TRUE(std::isfinite(v));
      expect_same_pose(forward_kinematics(kArm, *r.joints), p);
    }
  }
  EXPECT_GT(solved[0], 60000);
  EXPECT_GT(solved[1], 60000);
}

TEST(ArmKinematics, InverseOfForwardGivesTheJointsBackOnTheirBranch) {
  std::mt19937 rng(2);
  for (int i = 0; i < 100000; ++i) {
    const JointVector q = random_joints(rng);
    const IkResult r =
        inverse_kinematics(kArm, kLimits, forward_kinematics(kArm, q),
                           q[2] >= 0 ? Branch::kElbowPositive : Branch::kElbowNegative);
    ASSERT_TRUE(r.ok()) << to_string(r.error) << ": " << r.detail;
    for (int j = 0; j < 6; ++j) {
      const double e = j == 0 ? (*r.joints)[0] - q[0]
                              : wrap_angle((*r.joints)[static_cast<std::size_t>(j)] -
                                           q[static_cast<std::size_t>(j)]);
      ASSERT_NEAR(e, 0, 1e-9) << "joint " << j;
    }
  }
}

TEST(ArmKinematics, TheBranchNearestTheCurrentJointsIsChosen) {
  const JointVector q{0.3, 0.4, 1.0, -0.5, 0.2, 0.1};
  const ArmPose p = forward_kinematics(kArm, q);
  const IkResult near = inverse_kinematics(kArm, kLimits, p, q);
  ASSERT_TRUE(near.ok());
  EXPECT_GT((*near.joints)[2], 0);
  JointVector other = q;
  other[2] = -1.0;
  EXPECT_LT((*inverse_kinematics(kArm, kLimits, p, other).joints)[2], 0);
}

TEST(ArmKinematics, EveryFailureIsTypedAndNothingIsNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(inverse_kinematics(kArm, kLimits, {nan, 0, 0.8, 0, 0, 0}, Branch::kElbowPositive).error,
            IkError::kNotFinite);
  EXPECT_EQ(inverse_kinematics(kArm, kLimits,
                               {0.5, 0, 0.8, 0, std::numeric_limits<double>::infinity(), 0},
                               Branch::kElbowPositive)
                .error,
            IkError::kNotFinite);
  EXPECT_EQ(inverse_kinematics(kArm, kLimits, {3.0, 0, 0.8, 0, 0, 0}, Branch::kElbowPositive).error,
            IkError::kOutOfReach);
  EXPECT_EQ(inverse_kinematics(kArm, kLimits, {0.5, 0, 3.0, 0, 0, 0}, Branch::kElbowPositive).error,
            IkError::kOutOfReach);  // lift
  // The wrist joint exactly over the shoulder axis: heading along x, the tool l3 + L ahead of it.
  const double reach = kArm.l3 + kArm.l4 + kArm.l5;
  EXPECT_EQ(
      inverse_kinematics(kArm, kLimits, {reach, 0, 0.8, 0, 0, 0}, Branch::kElbowPositive).error,
      IkError::kSingular);
  const IkResult pitch =
      inverse_kinematics(kArm, kLimits, {0.5, 0.1, 0.8, 2.0, 0, 0}, Branch::kElbowPositive);
  EXPECT_EQ(pitch.error, IkError::kJointLimit);
  EXPECT_NE(pitch.detail.find("wrist_pitch"), std::string::npos);
  EXPECT_FALSE(reachable(kArm, kLimits, {3.0, 0, 0.8, 0, 0, 0}));
}

TEST(ArmKinematics, TheNearestReachablePoseIsOnTheBoundaryTowardsTheTarget) {
  const ArmPose far{2.0, 1.0, 2.5, 0.1, 0.3, 0.0};
  const ArmPose near = nearest_reachable(kArm, kLimits, far);
  EXPECT_TRUE(reachable(kArm, kLimits, near));
  EXPECT_DOUBLE_EQ(near.yaw, far.yaw);
  EXPECT_GT(near.x, 0.3);  // pushed out to the ring, towards (2, 1)
  EXPECT_LT(near.z, far.z);
}

TEST(ArmKinematics, TheJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const JointVector q = random_joints(rng);
    const Jacobian J = geometric_jacobian(kArm, q);
    const ArmPose p = forward_kinematics(kArm, q);
    for (int j = 0; j < 6; ++j) {
      JointVector dq = q;
      dq[static_cast<std::size_t>(j)] += 1e-7;
      const ArmPose p2 = forward_kinematics(kArm, dq);
      EXPECT_NEAR((p2.x - p.x) / 1e-7, J[0][static_cast<std::size_t>(j)], 1e-5);
      EXPECT_NEAR((p2.y - p.y) / 1e-7, J[1][static_cast<std::size_t>(j)], 1e-5);
      EXPECT_NEAR((p2.z - p.z) / 1e-7, J[2][static_cast<std::size_t>(j)], 1e-5);
    }
  }
}

TEST(NumericIk, ConvergesToTheAnalyticSolution) {
  const JointVector q{0.3, 0.4, 1.0, -0.5, 0.2, 0.1};
  const ArmPose p = forward_kinematics(kArm, q);
  JointVector start = q;
  for (auto& v : start) v += 0.1;
  const NumericIkResult n = numeric_ik(kArm, p, start);
  ASSERT_TRUE(n.converged);
  expect_same_pose(forward_kinematics(kArm, n.joints), p);
  EXPECT_GT(n.iterations, 1);
}

}  // namespace
}  // namespace mavi::manipulator
