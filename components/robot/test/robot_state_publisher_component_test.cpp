// mavi::RobotStatePublisher on a simulated clock, in one process: the URDF on robot_description,
// every fixed joint in one latched tf_static message, the movable joints of each joint_states on
// tf at its stamp, and what it does with partial, non-finite, unknown and malformed input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>

#include "mavi/robot/robot_description.hpp"
#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::robot {
namespace {

using namespace std::chrono_literals;

const RobotDescription& mavi() {
  static const RobotDescription d = RobotDescription::load(MAVI_ROBOT_URDF);
  return d;
}

class RobotStatePublisherTest : public ::testing::Test {
 protected:
  void start(std::map<std::string, ParameterValue> values = {
                 {"urdf_file", std::string(MAVI_ROBOT_URDF)}}) {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    options.clock = clock;
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::RobotStatePublisher");
    runtime->add_component("mavi::RobotStatePublisher", "rsp",
                           Parameters(type.description.parameters, values, "test"));
    auto& ctx = runtime->create_context("test");
    joints = ctx.create_publisher<sensor_msgs::msg::JointState>("joint_states", Qos::sensor_data());
    runtime->start(false);
    // Subscribed after the start: what is latched must still come.
    description = ctx.create_subscription<std_msgs::msg::String>(
        "robot_description", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::String> m) { urdf_text = m->data(); });
    tf_static = ctx.create_subscription<tf2_msgs::msg::TFMessage>(
        "tf_static", Qos::latched(10),
        [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) { statics.push_back(*m); });
    tf = ctx.create_subscription<tf2_msgs::msg::TFMessage>(
        "tf", Qos::reliable(100),
        [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) { moving.push_back(*m); });
    spin();
  }
  void TearDown() override {
    if (runtime) runtime->stop();
  }
  void spin() {
    clock->advance(1ms);
    runtime->spin_some();
  }
  void publish(const std::vector<std::string>& names, const std::vector<double>& positions) {
    sensor_msgs::msg::JointState m;
    stamp(m.header(), clock->now() - 3ms, "");  // the reading's own time, not the publisher's
    m.name(names);
    m.position(positions);
    joints->publish(m);
    last_stamp = m.header().stamp();
    spin();
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(100)));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joints;
  std::shared_ptr<Subscription<std_msgs::msg::String>> description;
  std::shared_ptr<Subscription<tf2_msgs::msg::TFMessage>> tf_static, tf;
  std::string urdf_text;
  std::vector<tf2_msgs::msg::TFMessage> statics, moving;
  builtin_interfaces::msg::Time last_stamp;
};

TEST_F(RobotStatePublisherTest, PublishesTheUrdfTextAndEveryFixedJointInOneLatchedMessage) {
  start();
  EXPECT_EQ(urdf_text, mavi().urdf_text());
  ASSERT_EQ(statics.size(), 1u) << "one message, as ROS 2's robot_state_publisher";
  TransformTree tree;
  EXPECT_EQ(add_transforms(tree, statics[0]), 0u);
  std::size_t fixed = 0;
  for (const Joint& j : mavi().joints()) fixed += j.movable() ? 0 : 1;
  EXPECT_EQ(statics[0].transforms().size(), fixed);
  for (const auto& t : statics[0].transforms()) EXPECT_EQ(t.header().stamp().sec(), 100);
  // The sensors' mounts, as the description has them.
  for (const std::string frame : {"laser", "body_imu_link", "ultrasonic_7", "arm_base_link"}) {
    const auto t = tree.lookup("base_link", frame);
    ASSERT_TRUE(t) << frame;
    EXPECT_TRUE(t->isApprox(mavi().fixed_transform(frame), 1e-12)) << frame;
  }
  EXPECT_FALSE(tree.lookup("base_link", "stereo_left_optical")) << "behind the head's joints";
  EXPECT_TRUE(moving.empty()) << "no joint_states yet, nothing moving is known";
}

TEST_F(RobotStatePublisherTest, TheMovableJointsOfAJointStatesGoOnTfAtItsStamp) {
  start();
  publish({"ptru_pan", "ptru_tilt", "ptru_roll", "lift", "shoulder", "elbow", "wrist_yaw",
           "wrist_pitch", "wrist_roll", "gripper", "base_gripper", "front_left_wheel",
           "front_right_wheel", "rear_left_wheel", "rear_right_wheel"},
          {0.4, -0.2, 0.1, 0.3, 0.5, -0.6, 0.7, 0.2, -1.0, 0.6, 0.3, 10.0, -2.0, 1.0, 0.5});
  ASSERT_EQ(moving.size(), 1u);
  EXPECT_EQ(moving[0].transforms().size(), 15u);
  for (const auto& t : moving[0].transforms()) {
    EXPECT_EQ(t.header().stamp().sec(), last_stamp.sec());
    EXPECT_EQ(t.header().stamp().nanosec(), last_stamp.nanosec());
  }
  // With tf_static, every frame of the description resolves, at the joints' positions.
  TransformTree tree;
  add_transforms(tree, statics.at(0));
  add_transforms(tree, moving[0]);
  const std::map<std::string, double> q{{"ptru_pan", 0.4},         {"ptru_tilt", -0.2},
                                        {"ptru_roll", 0.1},        {"lift", 0.3},
                                        {"shoulder", 0.5},         {"elbow", -0.6},
                                        {"wrist_yaw", 0.7},        {"wrist_pitch", 0.2},
                                        {"wrist_roll", -1},        {"gripper", 0.6},
                                        {"base_gripper", 0.3},     {"front_left_wheel", 10},
                                        {"front_right_wheel", -2}, {"rear_left_wheel", 1},
                                        {"rear_right_wheel", 0.5}};
  for (const std::string& frame : mavi().frames()) {
    const auto t = tree.lookup("base_link", frame);
    ASSERT_TRUE(t) << frame;
    const Eigen::Isometry3d expected =
        mavi().transform(frame, [&](const std::string& joint) { return q.at(joint); });
    EXPECT_TRUE(t->isApprox(expected, 1e-9)) << frame;
  }
}

TEST_F(RobotStatePublisherTest, APartialJointStatesPublishesThoseItNames) {
  start();
  publish({"ptru_pan"}, {0.4});
  ASSERT_EQ(moving.size(), 1u);
  ASSERT_EQ(moving[0].transforms().size(), 1u);
  EXPECT_EQ(moving[0].transforms()[0].header().frame_id(), "base_link");
  EXPECT_EQ(moving[0].transforms()[0].child_frame_id(), "ptru_pan_link");
  EXPECT_NEAR(moving[0].transforms()[0].transform().rotation().z(), std::sin(0.2), 1e-12);
}

TEST_F(RobotStatePublisherTest, NonFinitePositionsAreSkippedUnknownNamesIgnoredBadMessagesDropped) {
  start();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  publish({"shoulder", "elbow", "teleporter"}, {nan, 0.2, 1.0});
  ASSERT_EQ(moving.size(), 1u);
  ASSERT_EQ(moving[0].transforms().size(), 1u);
  EXPECT_EQ(moving[0].transforms()[0].child_frame_id(), "forearm_link");
  publish({"shoulder"}, {std::numeric_limits<double>::infinity()});
  publish({"shoulder", "elbow"}, {0.1});  // which position is whose? neither
  publish({"teleporter"}, {1.0});
  EXPECT_EQ(moving.size(), 1u) << "nothing to publish: no message";
  // Counted in the diagnostics.
  const ComponentContext* rsp = nullptr;
  for (const ComponentContext* c : runtime->contexts())
    if (c->name() == "rsp") rsp = c;
  ASSERT_TRUE(rsp);
  const Diagnostics::Report status = rsp->diagnostics().report();
  const auto value = [&](const std::string& key) {
    const auto it = status.values.find(key);
    return it == status.values.end() ? std::string("missing") : it->second;
  };
  EXPECT_EQ(value("skipped_non_finite"), "2");
  EXPECT_EQ(value("ignored_unknown"), "2");
  EXPECT_EQ(value("ignored_invalid"), "1");
  EXPECT_EQ(status.level, Diagnostics::Level::kWarn);
}

TEST_F(RobotStatePublisherTest, CreatesExactlyTheEndpointsItsDescriptionDeclares) {
  start();
  const ComponentContext* rsp = nullptr;
  for (const ComponentContext* c : runtime->contexts())
    if (c->name() == "rsp") rsp = c;
  ASSERT_TRUE(rsp);
  EXPECT_EQ(rsp->endpoints().size(), 4u);
  const auto wrong = endpoint_mismatches(
      ComponentRegistry::instance().get("mavi::RobotStatePublisher").description, rsp->endpoints(),
      true);
  EXPECT_TRUE(wrong.empty()) << ::testing::PrintToString(wrong);
}

TEST_F(RobotStatePublisherTest, AMissingOrBrokenUrdfIsAnErrorNamingIt) {
  try {
    start({{"urdf_file", std::string("/nonexistent/robot.urdf")}});
    FAIL() << "started without a description";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
  }
  const std::string broken = ::testing::TempDir() + "broken.urdf";
  std::ofstream(broken) << "<robot name=\"x\"><link";
  try {
    start({{"urdf_file", broken}});
    FAIL() << "started on a broken description";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mavi::robot
