#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavi/dcm/joint_goals.hpp"
#include "mavi/robot/robot_description.hpp"

namespace mavi::dcm {
namespace {

using std::chrono::milliseconds;

class JointGoalsTest : public ::testing::Test {
 protected:
  BusLayout layout = load_bus_layout(std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml");
  JointGoals goals{layout,
                   joint_limits(layout, robot::RobotDescription::load(std::string(MAVI_SOURCE_DIR) +
                                                                      "/params/mavi.urdf"))};

  JointGoals::Outcome position(std::vector<std::string> names, std::vector<double> q,
                               std::vector<double> v = {}, std::vector<double> e = {},
                               std::chrono::nanoseconds now = {}) {
    names_ = std::move(names);
    q_ = std::move(q);
    v_ = std::move(v);
    e_ = std::move(e);
    return goals.apply({0, names_, q_, v_, e_}, now);
  }
  JointGoals::Outcome velocity(std::vector<std::string> names, std::vector<double> v,
                               std::chrono::nanoseconds now = {}) {
    names_ = std::move(names);
    v_ = std::move(v);
    q_.clear();
    e_.clear();
    return goals.apply({1, names_, q_, v_, e_}, now);
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> q_, v_, e_;
};

TEST_F(JointGoalsTest, APositionGoalIsConvertedThroughOffsetAndDirection) {
  const auto out = position({"elbow"}, {0.0});
  EXPECT_EQ(out.accepted, 1u);
  EXPECT_TRUE(out.problems.empty());
  EXPECT_EQ(goals.by_name("elbow")->goal, 2048);  // offset −π: joint zero is mid-range
}

TEST_F(JointGoalsTest, AMirroredWheelTurnsTheOtherWay) {
  velocity({"front_left_wheel", "front_right_wheel"}, {1.0, 1.0});
  EXPECT_GT(*goals.by_name("front_left_wheel")->goal, 0);
  EXPECT_EQ(*goals.by_name("front_right_wheel")->goal, -*goals.by_name("front_left_wheel")->goal);
}

TEST_F(JointGoalsTest, NanInfAndUnknownNamesNeverReachAServo) {
  position({"elbow"}, {0.5});
  const auto before = goals.by_name("elbow")->goal;
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    const auto out = position({"elbow"}, {bad});
    EXPECT_EQ(out.rejected, 1u);
    EXPECT_EQ(goals.by_name("elbow")->goal, before);
  }
  const auto wheel = velocity({"front_left_wheel"}, {std::nan("")});
  EXPECT_EQ(wheel.rejected, 1u);
  EXPECT_FALSE(goals.by_name("front_left_wheel")->goal);
  const auto unknown = position({"elbw", "shoulder"}, {0.1, 0.2});
  EXPECT_EQ(unknown.rejected, 1u);
  EXPECT_EQ(unknown.accepted, 1u);  // the good entry still counts
  ASSERT_FALSE(unknown.problems.empty());
  EXPECT_NE(unknown.problems[0].find("elbw"), std::string::npos);
}

TEST_F(JointGoalsTest, BeyondTheLimitsIsClampedAndReported) {
  const auto out = position({"ptru_tilt"}, {2.0});  // limit 0.8 rad (mavi.urdf)
  EXPECT_EQ(out.clamped, 1u);
  ASSERT_EQ(out.problems.size(), 1u);
  EXPECT_NE(out.problems[0].find("clamped"), std::string::npos);
  EXPECT_EQ(goals.by_name("ptru_tilt")->goal,
            goals.by_name("ptru_tilt")->conversion.position_command(0.8)->raw);
  const auto fast = velocity({"rear_left_wheel"}, {50.0});  // limit 5 rad/s (mavi.urdf)
  EXPECT_EQ(fast.clamped, 1u);
  EXPECT_EQ(goals.by_name("rear_left_wheel")->goal,
            goals.by_name("rear_left_wheel")->conversion.velocity_command(5.0)->raw);
}

TEST(JointGoals, AServoWithoutLimitsIsAnError) {
  const BusLayout layout = load_bus_layout(std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml");
  try {
    JointGoals goals(layout, {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("front_left_wheel"), std::string::npos) << e.what();
  }
}

TEST_F(JointGoalsTest, TheModeFamilyMustMatchTheJoint) {
  EXPECT_EQ(velocity({"elbow"}, {1.0}).rejected, 1u);
  EXPECT_EQ(position({"front_left_wheel"}, {1.0}).rejected, 1u);
  EXPECT_FALSE(goals.by_name("elbow")->goal);
  EXPECT_FALSE(goals.by_name("front_left_wheel")->goal);
  std::vector<std::string> names{"elbow"};
  std::vector<double> q{0.0};
  EXPECT_EQ(goals.apply({7, names, q, {}, {}}, {}).rejected, 1u);  // no such mode
}

TEST_F(JointGoalsTest, MalformedCommandsAreRejectedWhole) {
  EXPECT_EQ(position({"elbow", "shoulder"}, {0.1}).rejected, 2u);              // a position missing
  EXPECT_EQ(position({"elbow", "elbow"}, {0.1, 0.2}).rejected, 2u);            // named twice
  EXPECT_EQ(position({"elbow", "shoulder"}, {0.1, 0.2}, {1.0}).rejected, 2u);  // speed limits short
  EXPECT_FALSE(goals.by_name("elbow")->goal);
}

TEST_F(JointGoalsTest, SpeedAndCurrentLimitsAreWrittenOnlyWhenTheyChange) {
  position({"gripper"}, {0.5}, {1.0}, {0.5});
  ServoGoal& g = *goals.by_name("gripper");
  EXPECT_TRUE(g.profile_dirty);
  EXPECT_TRUE(g.current_dirty);
  EXPECT_EQ(g.goal_current, std::lround(0.5 / kAmpsPerCurrentUnit));
  g.profile_dirty = g.current_dirty = false;
  position({"gripper"}, {0.6}, {1.0}, {0.5});
  EXPECT_FALSE(g.profile_dirty);
  EXPECT_FALSE(g.current_dirty);
  // A current limit is for current-based position joints only; a zero speed would mean "unlimited".
  EXPECT_EQ(position({"ptru_pan"}, {0.1}, {}, {1.0}).rejected, 1u);
  // Beyond the layout's max_current (2 A for the gripper): clamped to it, reported.
  const auto beyond = position({"gripper"}, {0.6}, {}, {3.0});
  EXPECT_EQ(beyond.clamped, 1u);
  EXPECT_EQ(g.goal_current, std::lround(2.0 / kAmpsPerCurrentUnit));
  EXPECT_EQ(position({"elbow"}, {0.1}, {0.0}).rejected, 1u);
  EXPECT_EQ(position({"gripper"}, {0.1}, {}, {-1.0}).rejected, 1u);
}

TEST_F(JointGoalsTest, TheWatchdogStopsWheelsWhoseCommandsStopped) {
  velocity({"front_left_wheel", "rear_left_wheel"}, {2.0, 2.0}, milliseconds(0));
  position({"elbow"}, {0.3}, {}, {}, milliseconds(0));
  velocity({"rear_left_wheel"}, {2.0}, milliseconds(150));
  EXPECT_TRUE(goals.enforce_watchdog(milliseconds(199), milliseconds(200)).empty());
  const auto stopped = goals.enforce_watchdog(milliseconds(201), milliseconds(200));
  EXPECT_EQ(stopped, std::vector<std::string>{"front_left_wheel"});
  EXPECT_EQ(goals.by_name("front_left_wheel")->goal, 0);
  EXPECT_NE(goals.by_name("rear_left_wheel")->goal, 0);
  EXPECT_EQ(goals.by_name("elbow")->goal,
            goals.by_name("elbow")->conversion.position_command(0.3)->raw);  // holds
  EXPECT_EQ(goals.enforce_watchdog(milliseconds(400), milliseconds(200)),
            std::vector<std::string>{"rear_left_wheel"});
  EXPECT_TRUE(
      goals.enforce_watchdog(milliseconds(900), milliseconds(200)).empty());  // reported once
}

}  // namespace
}  // namespace mavi::dcm
