// The wheel radius is one fact, the robot description's: the simulated base that the wheels move
// and the odometry that counts their turns both take it from params/mavi.urdf. A URDF with 0.1 m
// wheels instead of 0.076 m changes both together (the odometry still matches the ground truth,
// and the wheels turn 0.076/0.1 as fast for the same speed); the same URDF given to locomotion
// alone shows what a second copy of the radius would do (the odometry off by 0.1/0.076).
// The whole driving stack in real time, as square_odometry_test runs it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "realtime_priorities.hpp"
#include "sensor_msgs/msg/JointState.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, "test");
}

// params/mavi.urdf with every wheel's radius replaced, written to `path`.
std::string urdf_with_wheel_radius(double radius, const std::string& path) {
  std::ifstream in(find_params_file("mavi.urdf", "urdf_file"));
  std::stringstream text;
  text << in.rdbuf();
  std::ostringstream r;
  r << "cylinder radius=\"" << radius << "\"";
  const std::string edited =
      std::regex_replace(text.str(), std::regex("cylinder radius=\"0\\.076\""), r.str());
  EXPECT_NE(edited, text.str()) << "the URDF's wheels are not 0.076 m any more: update this test";
  std::ofstream(path) << edited;
  return path;
}

struct Drive {
  double truth_m = 0;      // how far the simulated base went (ground truth)
  double odom_m = 0;       // how far the odometry says it went
  double wheel_rad_s = 0;  // the front-left wheel's speed at cruise (joint_states)
};

// 0.3 m/s forward for 2 s from the study, facing east (2 m clear ahead), then still.
Drive drive(const std::string& sim_urdf, const std::string& locomotion_urdf,
            const std::string& link) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  runtime.add_component(
      "mavi::Simulator", "sim",
      resolve("mavi::Simulator",
              {{"link", link},
               {"urdf_file", sim_urdf},
               {"start_pose", std::vector<double>{14.0, 3.0, 0.0}},
               {"camera_rate_hz", 0.0},
               {"lidar_link", std::string()},
               {"status_period_s", 0.0},
               {"realtime_priority", std::int64_t{mavi::testing::kDevicePriority}},
               {"seed", std::int64_t{7}}}));
  runtime.executor("control", ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
  runtime.add_component(
      "mavi::Dcm", "dcm",
      resolve("mavi::Dcm", {{"port", link}, {"torque_on_start", true}, {"urdf_file", sim_urdf}}),
      "control");
  runtime.add_component("mavi::CollisionMonitor", "collision_monitor",
                        resolve("mavi::CollisionMonitor", {{"urdf_file", locomotion_urdf}}),
                        "control");
  runtime.add_component("mavi::Locomotion", "locomotion",
                        resolve("mavi::Locomotion", {{"urdf_file", locomotion_urdf}}), "control");
  ComponentContext& test = runtime.create_context("test");
  std::mutex mutex;
  std::optional<nav_msgs::msg::Odometry> first_odom, first_truth;
  nav_msgs::msg::Odometry odom, truth;
  double wheel = 0;
  auto odom_sub = test.create_subscription<nav_msgs::msg::Odometry>(
      "odom", Qos::reliable(10), [&](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        std::lock_guard<std::mutex> lock(mutex);
        odom = *m;
      });
  auto truth_sub = test.create_subscription<nav_msgs::msg::Odometry>(
      "sim/ground_truth", Qos::reliable(10), [&](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        std::lock_guard<std::mutex> lock(mutex);
        truth = *m;
      });
  std::atomic<bool> cruising{false};
  auto joints_sub = test.create_subscription<sensor_msgs::msg::JointState>(
      "joint_states", Qos::sensor_data(),
      [&](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
        for (std::size_t i = 0; i < m->name().size() && i < m->velocity().size(); ++i) {
          if (m->name()[i] == "front_left_wheel" && cruising) {
            std::lock_guard<std::mutex> lock(mutex);
            wheel = m->velocity()[i];
          }
        }
      });
  auto cmd = test.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", Qos::reliable(10));
  runtime.start();
  std::this_thread::sleep_for(1500ms);  // the DCM's start-up and torque
  {
    std::lock_guard<std::mutex> lock(mutex);
    first_odom = odom;
    first_truth = truth;
  }
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < 2s) {
    geometry_msgs::msg::Twist t;
    t.linear().x(0.3);
    cmd->publish(t);
    cruising = std::chrono::steady_clock::now() - start > 1s;  // past the ramp (0.6 m/s²)
    std::this_thread::sleep_for(20ms);
  }
  cruising = false;
  cmd->publish(geometry_msgs::msg::Twist{});
  std::this_thread::sleep_for(1500ms);
  Drive d;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto moved = [](const nav_msgs::msg::Odometry& a, const nav_msgs::msg::Odometry& b) {
      return std::hypot(b.pose().pose().position().x() - a.pose().pose().position().x(),
                        b.pose().pose().position().y() - a.pose().pose().position().y());
    };
    d.truth_m = moved(*first_truth, truth);
    d.odom_m = moved(*first_odom, odom);
    d.wheel_rad_s = wheel;
  }
  runtime.stop();
  std::printf("sim %s, locomotion %s: truth %.4f m, odometry %.4f m, wheel %.3f rad/s\n",
              sim_urdf.c_str(), locomotion_urdf.c_str(), d.truth_m, d.odom_m, d.wheel_rad_s);
  return d;
}

class WheelRadius : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("mavi_wheel_radius_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string bus() const { return (dir_ / "bus").string(); }
  std::filesystem::path dir_;
};

TEST_F(WheelRadius, TheUrdfsRadiusChangesTheOdometryAndTheSimulatorTogether) {
  const std::string big = urdf_with_wheel_radius(0.1, (dir_ / "big_wheels.urdf").string());
  const std::string normal = find_params_file("mavi.urdf", "urdf_file");
  const Drive as_built = drive(normal, normal, bus());
  const Drive bigger = drive(big, big, bus());
  ASSERT_GT(as_built.truth_m, 0.4) << "the base did not drive";
  ASSERT_GT(bigger.truth_m, 0.4) << "the base did not drive";
  // One radius for both: the odometry counts what the simulated floor did, whatever the radius,
  // and the same speed takes wheels that turn slower in the ratio of the radii.
  EXPECT_NEAR(as_built.odom_m / as_built.truth_m, 1.0, 0.03);
  EXPECT_NEAR(bigger.odom_m / bigger.truth_m, 1.0, 0.03);
  EXPECT_NEAR(bigger.wheel_rad_s / as_built.wheel_rad_s, 0.076 / 0.1, 0.03);
  EXPECT_NEAR(as_built.wheel_rad_s, 0.3 / 0.076, 0.1);
  // Locomotion alone with the big wheels (a second copy of the radius): its wheel speeds are for
  // 0.1 m wheels, the simulated base rolls on 0.076 m ones, and the odometry overstates the
  // distance by 0.1/0.076. This is what one owner of the radius prevents.
  const Drive split = drive(normal, big, bus());
  ASSERT_GT(split.truth_m, 0.3) << "the base did not drive";
  EXPECT_NEAR(split.odom_m / split.truth_m, 0.1 / 0.076, 0.05);
}

}  // namespace
