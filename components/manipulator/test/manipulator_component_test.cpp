// mavi::Manipulator on a simulated clock, in one process, with its default parameters (those of
// params/sim.yaml): the endpoints it creates are the ports its description declares, the
// grippers' "<gripper>/..." once for each gripper of arm.yaml, and a command on one gripper's
// topic moves that gripper only.
#include <gtest/gtest.h>

#include <algorithm>

#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"

namespace mavi::manipulator {
namespace {

using namespace std::chrono_literals;

class ManipulatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    options.clock = clock;
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::Manipulator");
    runtime->add_component("mavi::Manipulator", "manipulator",
                           Parameters(type.description.parameters, {}, "test"));
    auto& ctx = runtime->create_context("test");
    gripper_command = ctx.create_publisher<mavi_msgs::msg::GripperCommand>("base_gripper/command",
                                                                           Qos::reliable(10));
    commands_sub = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(10),
        [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) { commands.push_back(*m); });
    runtime->start(false);
  }
  void TearDown() override { runtime->stop(); }

  void run_for(Duration d) {
    const Time until = clock->now() + d;
    while (clock->now() < until) {
      clock->advance(1ms);
      runtime->spin_some();
    }
  }
  const ComponentContext& manipulator() const {
    for (const ComponentContext* c : runtime->contexts())
      if (c->name() == "manipulator") return *c;
    throw std::logic_error("no manipulator context");
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(30)));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<mavi_msgs::msg::GripperCommand>> gripper_command;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> commands_sub;
  std::vector<mavi_msgs::msg::JointCommand> commands;
};

TEST_F(ManipulatorTest, CreatesExactlyTheEndpointsItsDescriptionDeclares) {
  const std::vector<Endpoint> endpoints = manipulator().endpoints();
  const auto wrong = endpoint_mismatches(
      ComponentRegistry::instance().get("mavi::Manipulator").description, endpoints, true);
  EXPECT_TRUE(wrong.empty()) << ::testing::PrintToString(wrong);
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
