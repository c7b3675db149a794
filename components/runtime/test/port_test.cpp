#include "mavi/runtime/port.hpp"

#include <gtest/gtest.h>

#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"

namespace mavi {
namespace {

using Dir = TopicDescription::Direction;

TEST(Port, FillsItsPlaceholderAndMatchesItsInstancesOnly) {
  EXPECT_EQ(fill_topic("cmd_vel/<source>", "teleop"), "cmd_vel/teleop");
  EXPECT_EQ(fill_topic("range/ultrasonic_<n>", "3"), "range/ultrasonic_3");
  EXPECT_EQ(fill_topic("odom", ""), "odom");
  EXPECT_THROW(fill_topic("odom", "x"), std::logic_error);
  EXPECT_THROW(fill_topic("cmd_vel/<source>", ""), std::logic_error);
  EXPECT_TRUE(topic_matches("cmd_vel/<source>", "cmd_vel/teleop"));
  EXPECT_FALSE(topic_matches("cmd_vel/<source>", "cmd_vel/"));
  EXPECT_FALSE(topic_matches("cmd_vel/<source>", "cmd_vel_stamped"));
  EXPECT_TRUE(topic_matches("range/ultrasonic_<n>", "range/ultrasonic_11"));
  EXPECT_TRUE(topic_matches("odom", "odom"));
  // Several placeholders, filled in order.
  EXPECT_EQ(fill_topic("<command_topic>/<source>", {"cmd_vel_checked", "teleop"}),
            "cmd_vel_checked/teleop");
  EXPECT_THROW(fill_topic("<command_topic>/<source>", "teleop"), std::logic_error);
  EXPECT_THROW(fill_topic("<a>/<b>", {"x", ""}), std::logic_error);
  EXPECT_TRUE(topic_matches("<command_topic>/<source>", "base/checked/teleop"));
  EXPECT_FALSE(topic_matches("<command_topic>/<source>", "teleop"));
  EXPECT_TRUE(topic_matches("<input_topic>_stamped", "cmd_vel_stamped"));
  EXPECT_FALSE(topic_matches("<input_topic>_stamped", "cmd_vel"));
  EXPECT_TRUE(topic_matches("a.b/<x>", "a.b/c"));
  EXPECT_FALSE(topic_matches("a.b/<x>", "aXb/c"));
  EXPECT_FALSE(topic_matches("odom", "odom2"));
}

TEST(Port, DescribesItselfWithTheMessageTypeAndItsCondition) {
  const auto port = publishes<std_msgs::msg::Bool>("a/flag", Qos::latched(1), "on change", "why");
  const TopicDescription d = port.when("when enabled").describe();
  EXPECT_EQ(d.direction, Dir::kPublishes);
  EXPECT_EQ(d.topic, "a/flag");
  EXPECT_EQ(d.type, "std_msgs/msg/Bool");
  EXPECT_EQ(d.condition, "when enabled");
}

TEST(Port, TheContextRecordsWhatItCreatedAndMismatchesAreNamed) {
  RuntimeOptions options;
  options.enable_dds = false;
  Runtime runtime(options);
  ComponentContext& context = runtime.create_context("probe");
  const auto flag = publishes<std_msgs::msg::Bool>("flag", Qos::latched(1), "on change", "");
  const auto source =
      subscribes<std_msgs::msg::String>("in/<source>", Qos::reliable(10), "any", "");
  const auto never = publishes<std_msgs::msg::String>("never", Qos::reliable(10), "", "");
  context.create_publisher(flag);
  context.create_subscription(
      source, [](std::shared_ptr<const std_msgs::msg::String>) {}, "a");
  context.create_subscription(
      source, [](std::shared_ptr<const std_msgs::msg::String>) {}, "b");
  const auto endpoints = context.endpoints();
  ASSERT_EQ(endpoints.size(), 3u);
  EXPECT_EQ(endpoints[1].topic, "in/a");
  EXPECT_EQ(endpoints[1].declared, "in/<source>");

  ComponentDescription d;
  d.topics = {flag.describe(), source.describe()};
  EXPECT_TRUE(endpoint_mismatches(d, endpoints, true).empty());
  // A declared port never created, unless it is conditional.
  d.topics.push_back(never.describe());
  EXPECT_EQ(endpoint_mismatches(d, endpoints, true).size(), 1u);
  EXPECT_TRUE(endpoint_mismatches(d, endpoints, false).empty());
  d.topics.back() = never.when("when asked").describe();
  EXPECT_TRUE(endpoint_mismatches(d, endpoints, true).empty());
  // An endpoint created without a port, or from a port describe() leaves out.
  context.create_publisher<std_msgs::msg::String>("raw");
  d.topics = {flag.describe()};
  const auto wrong = endpoint_mismatches(d, context.endpoints(), false);
  ASSERT_EQ(wrong.size(), 3u);
  EXPECT_NE(wrong[0].find("in/a"), std::string::npos);
  EXPECT_NE(wrong[2].find("without a declared port"), std::string::npos);
}

// A component that declares one topic and creates another: a description that drifted.
class Drifted : public Component {
 public:
  static ComponentDescription describe() {
    ComponentDescription d;
    d.topics = {publishes<std_msgs::msg::Bool>("declared", Qos::reliable(1), "", "").describe()};
    return d;
  }
  explicit Drifted(ComponentContext& context) : Component(context) {
    context.create_publisher<std_msgs::msg::Bool>("undeclared");
  }
};
const RegisterComponent<Drifted> kDrifted{"test::Drifted"};

TEST(Port, TheRuntimeRefusesAComponentThatCreatesWhatItsDescriptionDoesNotDeclare) {
  RuntimeOptions options;
  options.enable_dds = false;
  Runtime runtime(options);
  try {
    runtime.add_component("test::Drifted", "drifted", {});
    FAIL() << "built";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'undeclared'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("drifted"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(runtime.contexts().empty());
}

}  // namespace
}  // namespace mavi
