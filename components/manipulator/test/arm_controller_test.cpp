// The arm controller against a plant of its own: each joint follows its setpoint with the servos'
// lag, and draws the current that gravity, friction and an optional push on the tool need.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavi/manipulator/arm_controller.hpp"
#include "mavi/robot/robot_description.hpp"

namespace mavi::manipulator {
namespace {

const ArmDescription kArm = load_arm_description(
    std::string(MAVI_SOURCE_DIR) + "/params/arm.yaml",
    robot::RobotDescription::load(std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf"));

struct Plant {
  JointVector q{0.30, 0.6, 1.4, -0.8, 0.0, 0.0};
  JointVector v{};
  Wrench push;  // on the tool, arm frame
  MeasuredJoints measure() const {
    MeasuredJoints m;
    m.position = q;
    m.velocity = v;
    const JointVector g = gravity_forces(kArm.statics, q), c = joint_forces(kArm.geometry, q, push);
    for (std::size_t j = 0; j < 6; ++j) {
      m.current[j] = -(g[j] + c[j]) * amps_per_unit_force(kArm.statics, j) +
                     0.05 * motor_rate(kArm.statics, j, v[j]);
    }
    return m;
  }
  void follow(const JointVector& setpoint, double dt) {
    for (std::size_t j = 0; j < 6; ++j) {
      const double next = q[j] + (setpoint[j] - q[j]) * (1 - std::exp(-8.0 * dt));
      v[j] = (next - q[j]) / dt;
      q[j] = next;
    }
  }
};

struct ArmRun {
  ArmController c{kArm, ArmControllerOptions{}};
  Plant plant;
  double t = 0;
  // A joint goal for the shoulder, 0.3 s into its swing.
  void swing_the_shoulder() {
    steps(1);
    std::array<std::optional<double>, 6> joints{};
    joints[1] = -0.6;
    EXPECT_FALSE(c.joint_goal(joints));
    steps(30);
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) {
      MeasuredJoints m = plant.measure();
      m.stamp = t;
      const auto s = c.step(m, t);
      ASSERT_TRUE(s);
      plant.follow(*s, 0.01);
      t += 0.01;
    }
  }
};

TEST(ArmController, APoseGoalIsReachedAlongAStraightLine) {
  ArmRun r;
  r.steps(1);
  const ArmPose start = r.c.measured_pose();
  ArmPose goal = start;
  goal.x += 0.10;
  goal.y -= 0.15;
  ASSERT_FALSE(r.c.pose_goal(goal));
  EXPECT_EQ(r.c.status().state, "moving");
  double worst = 0;
  for (int i = 0; i < 2000 && r.c.status().state == "moving"; ++i) {
    r.steps(1);
    const ArmPose p = r.c.measured_pose();
    // Distance from the segment start → goal.
    const double dx = goal.x - start.x, dy = goal.y - start.y;
    const double s =
        std::clamp(((p.x - start.x) * dx + (p.y - start.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    worst = std::max(worst, std::hypot(p.x - start.x - s * dx, p.y - start.y - s * dy) +
                                std::fabs(p.z - start.z));
  }
  EXPECT_EQ(r.c.status().result, "reached") << r.c.status().reason;
  EXPECT_EQ(r.c.status().progress, 1.0);
  EXPECT_LT(worst, 0.005);
  EXPECT_NEAR(r.c.measured_pose().x, goal.x, 0.002);
  EXPECT_LT(r.c.wrench().force_norm(), 1.0) << "free motion is no contact";
}

TEST(ArmController, GoalsItCannotReachAreRefusedAndNothingMoves) {
  ArmRun r;
  r.steps(1);
  const JointVector before = r.plant.q;
  ArmPose far = r.c.measured_pose();
  far.x = 2.0;
  ASSERT_TRUE(r.c.pose_goal(far));
  EXPECT_EQ(r.c.status().result, "rejected");
  EXPECT_NE(r.c.status().reason.find("out of reach"), std::string::npos) << r.c.status().reason;
  ArmPose nan = r.c.measured_pose();
  nan.z = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(r.c.pose_goal(nan));
  std::array<std::optional<double>, 6> joints{};
  joints[1] = 3.0;  // beyond the shoulder's 2.5
  const auto why = r.c.joint_goal(joints);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("shoulder"), std::string::npos) << *why;
  EXPECT_TRUE(r.c.twist({std::numeric_limits<double>::infinity(), 0, 0}, {0, 0, 0}, r.t));
  r.steps(50);
  EXPECT_EQ(r.c.status().state, "idle");
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(r.plant.q[j], before[j], 1e-12);
}

TEST(ArmController, ATwistPushedPastTheWorkspaceStopsAtItsBoundaryAndEndsWhenTheTwistsStop) {
  ArmRun r;
  r.steps(1);
  // Straight out, far beyond the reach, for 6 s at 0.2 m/s.
  for (int i = 0; i < 600; ++i) {
    const ArmPose p = r.c.measured_pose();
    ASSERT_FALSE(r.c.twist({0.2 * std::cos(p.yaw), 0.2 * std::sin(p.yaw), 0}, {0, 0, 0}, r.t));
    r.steps(1);
  }
  EXPECT_EQ(r.c.status().state, "teleop");
  EXPECT_NE(r.c.status().reason.find("workspace boundary"), std::string::npos)
      << r.c.status().reason;
  for (double q : r.plant.q) EXPECT_TRUE(std::isfinite(q));
  EXPECT_TRUE(reachable(kArm.geometry, kArm.limits, r.c.measured_pose()));
  r.steps(30);  // no twist for 0.3 s
  EXPECT_EQ(r.c.status().state, "idle");
  EXPECT_EQ(r.c.status().result, "stopped");
}

TEST(ArmController, APushOnTheToolAbortsTheMotionAndTheEstimatePointsAlongIt) {
  ArmRun r;
  r.swing_the_shoulder();
  ASSERT_EQ(r.c.status().state, "moving");
  r.plant.push.force = {0.0, 15.0, -5.0};
  r.steps(10);
  EXPECT_EQ(r.c.status().state, "holding");
  EXPECT_EQ(r.c.status().result, "aborted");
  EXPECT_NE(r.c.status().reason.find("collision"), std::string::npos) << r.c.status().reason;
  const Wrench& w = r.c.wrench();
  const double cosine =
      (w.force[1] * 15.0 - w.force[2] * 5.0) / (w.force_norm() * std::hypot(15.0, 5.0));
  EXPECT_GT(cosine, 0.99);
  EXPECT_NEAR(w.force_norm(), std::hypot(15.0, 5.0), 1.0);
}

// The bus lost the readings after one taken during a knock (a bus that drops replies under load):
// the estimate stands over the gap, but the gap is no evidence of a collision. Before, the 80 ms
// without a reading counted as 80 ms over the threshold and aborted the move.
TEST(ArmController, OneReadingOverTheThresholdDoesNotCountForTheGapAfterIt) {
  ArmRun r;
  r.swing_the_shoulder();
  ASSERT_EQ(r.c.status().state, "moving");
  r.plant.push.force = {0.0, 25.0, 0.0};
  r.steps(3);  // the knock: its readings reach the estimate (which lags by half its 50 ms span)
  MeasuredJoints knock = r.plant.measure();
  knock.stamp = r.t;
  for (int i = 0; i < 8; ++i) {  // the last reading, for 80 ms: nothing new came
    const auto s = r.c.step(knock, r.t);
    ASSERT_TRUE(s);
    r.plant.follow(*s, 0.01);
    r.t += 0.01;
  }
  EXPECT_GT(r.c.wrench().force_norm(), 15.0) << "the estimate stands over the gap";
  r.plant.push.force = {0.0, 0.0, 0.0};
  r.steps(20);
  EXPECT_EQ(r.c.status().state, "moving") << r.c.status().reason;
  // A push that the readings keep showing still stops it.
  r.plant.push.force = {0.0, 15.0, -5.0};
  r.steps(10);
  EXPECT_EQ(r.c.status().result, "aborted");
}

}  // namespace
}  // namespace mavi::manipulator
