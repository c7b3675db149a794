// mavi::Manipulator on a simulated clock, in one process, with its default parameters (those of
// params/sim.yaml): the endpoints it creates are the ports its description declares, the
// grippers' "<gripper>/..." once for each gripper of arm.yaml, and a command on one gripper's
// topic moves that gripper only. The emergency stop against servos that follow every goal at once
// (an ideal DCM, below): the goal aborted, the arm held, goals and gripper commands refused.
#include <gtest/gtest.h>

#include <algorithm>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "sensor_msgs/msg/JointState.hpp"

namespace mavi::manipulator {
namespace {

using namespace std::chrono_literals;

class ManipulatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    runtime = mavi::testing::in_process_runtime(clock);
    mavi::testing::add_component(*runtime, "mavi::Manipulator", "manipulator");
    auto& ctx = runtime->create_context("test");
    gripper_command = ctx.create_publisher<mavi_msgs::msg::GripperCommand>("base_gripper/command",
                                                                           Qos::reliable(10));
    commands_sub = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(10),
        [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) { commands.push_back(*m); });
    runtime->start(false);
  }
  void TearDown() override { runtime->stop(); }

  void run_for(Duration d) { mavi::testing::run_for(*runtime, *clock, d); }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(30)));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<mavi_msgs::msg::GripperCommand>> gripper_command;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> commands_sub;
  std::vector<mavi_msgs::msg::JointCommand> commands;
};

TEST_F(ManipulatorTest, CreatesExactlyTheEndpointsItsDescriptionDeclares) {
  EXPECT_EQ(mavi::testing::endpoint_mismatches_of(*runtime, "manipulator"), "");
  const std::vector<Endpoint> endpoints =
      mavi::testing::context_of(*runtime, "manipulator").endpoints();
  std::vector<std::string> gripper_topics;
  for (const Endpoint& e : endpoints)
    if (e.declared.starts_with("<gripper>")) gripper_topics.push_back(e.topic);
  std::sort(gripper_topics.begin(), gripper_topics.end());
  EXPECT_EQ(gripper_topics, (std::vector<std::string>{"base_gripper/command", "base_gripper/state",
                                                      "gripper/command", "gripper/state"}));
}

// The manipulator against an ideal DCM: every 10 ms, joint_states with each joint where its last
// goal put it. Compliance is out of the way (collision_force_n at its top: with no currents in the
// readings the estimate is the arm's own weight); what is tested is who commands what.
class ManipulatorEstopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    runtime = mavi::testing::in_process_runtime(clock);
    mavi::testing::add_component(*runtime, "mavi::Manipulator", "manipulator",
                                 {{"collision_force_n", 500.0}});
    auto& ctx = runtime->create_context("test");
    estop = ctx.create_publisher<std_msgs::msg::Bool>(kEmergencyStopTopic, emergency_stop_qos());
    joint_goal =
        ctx.create_publisher<sensor_msgs::msg::JointState>("arm/joint_goal", Qos::reliable(10));
    pose_goal =
        ctx.create_publisher<geometry_msgs::msg::PoseStamped>("arm/pose_goal", Qos::reliable(10));
    twist = ctx.create_publisher<geometry_msgs::msg::TwistStamped>("arm/twist", Qos::reliable(10));
    gripper =
        ctx.create_publisher<mavi_msgs::msg::GripperCommand>("gripper/command", Qos::reliable(10));
    joint_states =
        ctx.create_publisher<sensor_msgs::msg::JointState>("joint_states", Qos::sensor_data());
    commands_sub = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(10),
        [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) {
          for (std::size_t i = 0; i < m->name().size() && i < m->position().size(); ++i)
            position[m->name()[i]] = m->position()[i];
          commands.push_back(*m);
        });
    status_sub = ctx.create_subscription<mavi_msgs::msg::ArmStatus>(
        "arm/status", Qos::latched(1),
        [this](std::shared_ptr<const mavi_msgs::msg::ArmStatus> m) { status = *m; });
    ctx.create_timer(10ms, [this] {
      sensor_msgs::msg::JointState m;
      stamp(m.header(), clock->now(), "");
      for (const auto& [name, q] : position) {
        m.name().push_back(name);
        m.position().push_back(q);
        m.velocity().push_back(0);
        m.effort().push_back(0);
      }
      joint_states->publish(m);
    });
    runtime->start(false);
    run_for(200ms);  // the first readings: the controller holds where the arm is
  }
  void TearDown() override { runtime->stop(); }

  void run_for(Duration d) { mavi::testing::run_for(*runtime, *clock, d); }
  void emergency_stop(bool engaged) {
    std_msgs::msg::Bool m;
    m.data(engaged);
    estop->publish(m);
  }
  void move_shoulder_to(double q) {
    sensor_msgs::msg::JointState m;
    m.name({"shoulder"});
    m.position({q});
    joint_goal->publish(m);
  }
  // The arm joints' goals in the last command that had them.
  std::vector<double> arm_goals() const {
    for (auto c = commands.rbegin(); c != commands.rend(); ++c)
      if (!c->name().empty() && c->name()[0] == "lift")
        return std::vector<double>(c->position().begin(), c->position().begin() + 6);
    return {};
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(30)));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> estop;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joint_goal, joint_states;
  std::shared_ptr<Publisher<geometry_msgs::msg::PoseStamped>> pose_goal;
  std::shared_ptr<Publisher<geometry_msgs::msg::TwistStamped>> twist;
  std::shared_ptr<Publisher<mavi_msgs::msg::GripperCommand>> gripper;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> commands_sub;
  std::shared_ptr<Subscription<mavi_msgs::msg::ArmStatus>> status_sub;
  // Where each joint is: the start (a bent arm, grippers open), then its last goal.
  std::map<std::string, double> position{
      {"lift", 0.3},      {"shoulder", 0.6},   {"elbow", 1.4},   {"wrist_yaw", -0.8},
      {"wrist_pitch", 0}, {"wrist_roll", 0.0}, {"gripper", 0.0}, {"base_gripper", 0.0}};
  std::vector<mavi_msgs::msg::JointCommand> commands;
  mavi_msgs::msg::ArmStatus status;
};

TEST_F(ManipulatorEstopTest, TheEmergencyStopAbortsTheGoalAndHoldsTheArmUntilReleased) {
  move_shoulder_to(1.4);  // 0.8 rad at 1 rad/s, 2 rad/s²: 1.3 s
  run_for(400ms);
  ASSERT_EQ(status.state(), "moving") << status.reason();
  const std::uint32_t goal = status.goal_id();
  emergency_stop(true);
  run_for(20ms);
  EXPECT_EQ(status.state(), "holding");
  EXPECT_EQ(status.result(), "aborted");
  EXPECT_EQ(status.reason(), "emergency stop");
  const std::vector<double> held = arm_goals();
  ASSERT_EQ(held.size(), 6u);
  EXPECT_GT(held[1], 0.62) << "stopped on the way, where it was";
  EXPECT_LT(held[1], 1.2);
  // For two seconds, every kind of goal and a gripper command: all refused, the arm held.
  commands.clear();
  for (int k = 0; k < 200; ++k) {
    geometry_msgs::msg::TwistStamped t;
    t.header().frame_id("base_link");
    t.twist().linear().x(0.05);
    twist->publish(t);
    if (k == 50) move_shoulder_to(0.0);
    if (k == 100) {
      geometry_msgs::msg::PoseStamped p;
      p.header().frame_id("base_link");
      p.pose().position().x(0.5);
      p.pose().position().z(0.6);
      p.pose().orientation().w(1);
      pose_goal->publish(p);
    }
    if (k == 150) {
      mavi_msgs::msg::GripperCommand close;
      close.action(mavi_msgs::msg::GripperCommand_Constants::CLOSE);
      gripper->publish(close);
    }
    run_for(10ms);
    ASSERT_EQ(arm_goals(), held) << "at " << k * 10 << " ms";
    ASSERT_EQ(status.state(), "holding");
  }
  EXPECT_EQ(status.result(), "rejected");
  EXPECT_EQ(status.reason(), "emergency stop engaged");
  EXPECT_EQ(status.goal_id(), goal) << "no goal began";
  for (const auto& c : commands)
    for (const auto& name : c.name()) EXPECT_NE(name, "gripper") << "the gripper's goal stands";
  EXPECT_EQ(position["gripper"], 0.0);
  // Released: it holds on until a goal comes, then that goal runs.
  emergency_stop(false);
  run_for(200ms);
  EXPECT_EQ(arm_goals(), held);
  EXPECT_EQ(status.state(), "holding");
  move_shoulder_to(0.6);
  run_for(100ms);
  EXPECT_EQ(status.state(), "moving");
  EXPECT_EQ(status.goal_id(), goal + 1);
  EXPECT_LT(arm_goals()[1], held[1]);
  run_for(2s);
  EXPECT_EQ(status.result(), "reached");
}

// Teleoperation stopped by the emergency stop: the twists that go on coming start nothing again.
TEST_F(ManipulatorEstopTest, TheEmergencyStopEndsTeleoperation) {
  auto send_twist = [&] {
    geometry_msgs::msg::TwistStamped t;
    t.header().frame_id("base_link");
    t.twist().linear().z(0.005);  // the lift: 5 mm/s
    twist->publish(t);
  };
  for (int k = 0; k < 20; ++k) send_twist(), run_for(10ms);
  ASSERT_EQ(status.state(), "teleop") << status.reason();
  emergency_stop(true);
  send_twist();
  run_for(20ms);  // the next cycle publishes the status
  EXPECT_EQ(status.state(), "holding");
  const std::vector<double> held = arm_goals();
  for (int k = 0; k < 50; ++k) send_twist(), run_for(10ms);
  EXPECT_EQ(arm_goals(), held);
  emergency_stop(false);
  for (int k = 0; k < 20; ++k) send_twist(), run_for(10ms);
  EXPECT_EQ(status.state(), "teleop") << "a twist after the release is a new goal";
}

TEST_F(ManipulatorTest, AGrippersCommandTopicMovesThatGripperOnly) {
  run_for(50ms);
  EXPECT_TRUE(commands.empty()) << "no joint_states yet and no gripper asked: nothing to send";
  mavi_msgs::msg::GripperCommand open;
  open.action(mavi_msgs::msg::GripperCommand_Constants::OPEN);
  gripper_command->publish(open);
  run_for(50ms);
  ASSERT_EQ(commands.size(), 1u) << "the goal is sent once";
  EXPECT_EQ(commands[0].name(), std::vector<std::string>{"base_gripper"});
}

}  // namespace
}  // namespace mavi::manipulator
