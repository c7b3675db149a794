// The simulator on a simulated clock: a minute of robot time, stepped as fast as the machine can,
// with the wheels turning — it must finish well under a minute and move the robot exactly as far
// as the same minute would in real time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "mavi/dcm/bus_master.hpp"
#include "mavi/dcm/joint_conversion.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "nav_msgs/msg/Odometry.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

TEST(SimClock, SixtySecondsOfRobotTimeFinishWellUnderSixty) {
  auto clock = std::make_shared<SimClock>();
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  options.clock = clock;
  Runtime runtime(options);
  const std::string link = "/tmp/mavi_sim_clock_" + std::to_string(getpid());
  const auto& type = ComponentRegistry::instance().get("mavi::Simulator");
  runtime.add_component("mavi::Simulator", "sim",
                        Parameters(type.description.parameters,
                                   {{"link", link},
                                    {"step_with_clock", true},
                                    {"line_timing", false},
                                    {"camera_rate_hz", 0.0},
                                    {"lidar_link", std::string()},
                                    {"status_period_s", 0.0},
                                    {"slip_linear", 0.0},
                                    {"slip_yaw", 0.0},
                                    {"lateral_efficiency", 1.0}},
                                   "test"));
  std::size_t truths = 0;
  double x = 0;
  auto sub = runtime.create_context("test").create_subscription<nav_msgs::msg::Odometry>(
      "sim/ground_truth", Qos::reliable(10), [&](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        ++truths;
        x = m->pose().pose().position().x();
      });
  runtime.start(false);
  // The wheels forward at 2 rad/s, written over the bus as the DCM would (torque on, goal
  // velocity).
  const dcm::BusLayout layout = dcm::load_bus_layout(find_params_file("robot_bus.yaml", "bus"));
  serial::SerialPort port(link, layout.baud);
  dcm::BusMaster master(port);
  std::int64_t goal = 0;
  for (const char* role :
       {"front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"}) {
    const dcm::DeviceSpec& spec = *layout.by_role(role);
    goal = dcm::JointConversion(spec, dcm::JointLimits{}).velocity_command(2.0)->raw;
    const std::uint8_t id[] = {spec.id};
    std::vector<std::uint8_t> torque{1}, velocity;
    dcm::put_le(velocity, static_cast<std::uint32_t>(goal), 4);
    ASSERT_TRUE(
        master.transact(dcm::write(spec.id, dcm::mx106_address::kTorqueEnable, torque), id, 50ms)
            .front());
    ASSERT_TRUE(
        master.transact(dcm::write(spec.id, dcm::mx106_address::kGoalVelocity, velocity), id, 50ms)
            .front());
  }
  const auto started = std::chrono::steady_clock::now();
  for (int ms = 0; ms < 60'000; ++ms) {
    clock->advance(1ms);
    runtime.spin_some();
  }
  const double real_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  runtime.stop();
  std::cout << "60 s of robot time took " << real_s << " s\n";
  EXPECT_LT(real_s, 20.0);
  EXPECT_NEAR(static_cast<double>(truths), 6000,
              1);  // 100 Hz of simulated time (the last may still be queued)
  // 83 units of 0.229 rpm = 1.990 rad/s, × 0.076 m, for 60 s less the servos' 50 ms lag.
  const double v = 83 * 0.229 * 2 * M_PI / 60 * 0.076;
  EXPECT_NEAR(x - 1.0, v * (60.0 - 0.05), 0.01);
}

}  // namespace
