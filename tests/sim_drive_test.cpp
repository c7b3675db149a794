// The simulated MAVI driven through the DCM's joint commands (no locomotion controller): straight,
// sideways and turning on the spot, the ground truth must move as the Mecanum kinematics say. The
// simulator and the DCM run as the launch file would run them, over the pty, in real time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <mutex>
#include <thread>

#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "realtime_priorities.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

constexpr double kRadius = 0.076, kLxPlusLy = 0.225 + 0.215;  // params/robot_bus.yaml

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, "test");
}

double yaw_of(const nav_msgs::msg::Odometry& m) {
  return 2 * std::atan2(m.pose().pose().orientation().z(), m.pose().pose().orientation().w());
}

TEST(SimDrive, WheelCommandsMoveTheGroundTruthAsTheMecanumKinematicsSay) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const std::string link = "/tmp/mavi_sim_drive_" + std::to_string(getpid());
  runtime.add_component(
      "mavi::Simulator", "sim",
      resolve("mavi::Simulator",
              {{"link", link},
               {"start_pose", std::vector<double>{5.0, 9.8, 0.0}},  // the living room
               {"slip_linear", 0.0},
               {"slip_yaw", 0.0},
               {"lateral_efficiency", 1.0},
               {"status_period_s", 0.0},
               {"realtime_priority", std::int64_t{mavi::testing::kDevicePriority}}}));
  runtime.executor("dcm", ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
  runtime.add_component("mavi::Dcm", "dcm",
                        resolve("mavi::Dcm", {{"port", link}, {"torque_on_start", true}}), "dcm");
  ComponentContext& test = runtime.create_context("test");
  std::mutex mutex;
  nav_msgs::msg::Odometry truth;
  bool have_truth = false;
  auto sub = test.create_subscription<nav_msgs::msg::Odometry>(
      "sim/ground_truth", Qos::reliable(10), [&](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        std::lock_guard<std::mutex> lock(mutex);
        truth = *m;
        have_truth = true;
      });
  auto commands =
      test.create_publisher<mavi_msgs::msg::JointCommand>("joint_commands", Qos::reliable(10));
  std::array<double, 4> wheels{};  // front-left, front-right, rear-left, rear-right, rad/s
  test.create_timer(20ms, [&] {
    mavi_msgs::msg::JointCommand c;
    c.mode(mavi_msgs::msg::JointCommand_Constants::MODE_VELOCITY);
    c.name({"front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"});
    std::lock_guard<std::mutex> lock(mutex);
    c.velocity({wheels[0], wheels[1], wheels[2], wheels[3]});
    commands->publish(std::move(c));
  });
  runtime.start();
  auto current = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return truth;
  };
  auto drive = [&](std::array<double, 4> w) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      wheels = w;
    }
    std::this_thread::sleep_for(800ms);  // the servos settle within 0.25 s
    const auto during = current();
    {
      std::lock_guard<std::mutex> lock(mutex);
      wheels = {};
    }
    std::this_thread::sleep_for(400ms);
    return during;
  };
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(have_truth);
  const auto start = current();
  // The wheels turn at 2 rad/s as joints; the DCM's goal is 83 units of 0.229 rpm = 1.990 rad/s.
  const double w = 83 * 0.229 * 2 * M_PI / 60;
  const auto forward = drive({2, 2, 2, 2});
  EXPECT_NEAR(forward.twist().twist().linear().x(), kRadius * w, 0.02 * kRadius * w);
  EXPECT_NEAR(forward.twist().twist().linear().y(), 0.0, 1e-3);
  EXPECT_NEAR(forward.twist().twist().angular().z(), 0.0, 1e-3);
  const auto left = drive({-2, 2, 2, -2});
  EXPECT_NEAR(left.twist().twist().linear().x(), 0.0, 1e-3);
  EXPECT_NEAR(left.twist().twist().linear().y(), kRadius * w, 0.02 * kRadius * w);
  const auto turn = drive({-2, 2, -2, 2});
  EXPECT_NEAR(turn.twist().twist().linear().x(), 0.0, 1e-3);
  EXPECT_NEAR(turn.twist().twist().angular().z(), kRadius * w / kLxPlusLy,
              0.02 * kRadius * w / kLxPlusLy);
  const auto end = current();
  runtime.stop();
  // It went forward, then left, then turned counter-clockwise, and stopped in between.
  EXPECT_GT(end.pose().pose().position().x() - start.pose().pose().position().x(), 0.1);
  EXPECT_GT(end.pose().pose().position().y() - start.pose().pose().position().y(), 0.1);
  EXPECT_GT(yaw_of(end) - yaw_of(start), 0.2);
  EXPECT_NEAR(end.twist().twist().linear().x(), 0.0, 1e-3);
}

}  // namespace
