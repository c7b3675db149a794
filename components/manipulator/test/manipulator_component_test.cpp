// mavi::Manipulator on a simulated clock, in one process, with its default parameters (those of
// params/sim.yaml): the endpoints it creates are the ports its description declares, the
// grippers' "<gripper>/..." once for each gripper of arm.yaml, and a command on one gripper's
// topic moves that gripper only.
#include <gtest/gtest.h>

#include <algorithm>

#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"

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
