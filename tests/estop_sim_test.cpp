// The emergency stop on the simulated MAVI, in real time: mavi::Simulator, mavi::Dcm over the pty,
// mavi::CollisionMonitor, mavi::Locomotion and mavi::Manipulator as params/sim.yaml assembles them.
// The base drives at 0.3 m/s under teleop and the arm's shoulder turns at 1 rad/s; estop true;
// teleop goes on. The ground truth (sim/ground_truth, sim/arm_joints: the simulated world, not what
// the DCM reads) must come to rest and stay there until estop false, after which the same teleop
// drives the base again. The times are printed (key=value).
//
// Stopped: the base's true speed below 1 cm/s (and its yaw rate below 0.01 rad/s), every arm joint
// within 2 mrad (the lift 0.2 mm) of where it ends up; at rest: the base's speed exactly zero on
// the servos' velocity resolution (0.9 mm/s).
//
// What bounds the times is the servos, not the stop. The wheel goals are at zero 0.1 s after the
// stop reaches locomotion (estop_deceleration, 3 m/s², tested in locomotion_component_test), plus
// one locomotion and one DCM cycle (10 ms each). The simulated MX-106 follows its velocity goal as
// a first-order lag of τ = 50 ms, so however the goal falls, the speed takes τ ln(v / 1 cm/s) =
// 0.17 s from 0.3 m/s after the goal reaches zero: even a step to zero (6 m/s² at its start, which
// would skid or tip the real base) is below 1 cm/s only after about 0.19 s, and the 3 m/s² ramp
// after about 0.24 s (a simulation of both loops, 1 ms steps, worst phase). The arm holds as
// arm/stop holds it, at its setpoint of the moment; the servos' position loop (Kp = 8/s behind the
// same 50 ms lag) is a damped oscillation that decays at 10/s, so it settles within 2 mrad in about
// 0.35 s from 1 rad/s. The bounds below are those figures with a margin for a loaded machine; the
// measured times are printed (key=value).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <thread>

#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "realtime_priorities.hpp"
#include "sensor_msgs/msg/JointState.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

constexpr double kStoppedSpeed = 0.01;   // m/s
constexpr double kStoppedYaw = 0.01;     // rad/s
constexpr double kStoppedJoint = 0.002;  // rad; the lift (m) counts ten times, as in arm.yaml's

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, "test");
}

double seconds_of(const std_msgs::msg::Header& h) {
  return h.stamp().sec() + h.stamp().nanosec() * 1e-9;
}

struct BaseSample {
  double t, speed, yaw_rate, x;
};
struct ArmSample {
  double t;
  std::array<double, 6> q;
};

TEST(EstopSim, TheBaseAndTheArmStopAndStayStoppedUntilReleased) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const std::string link = "/tmp/mavi_estop_" + std::to_string(getpid());
  // The study, facing east, 2 m clear ahead (tests/square_odometry_test.cpp drives there); no slip,
  // so that what is measured is the stop alone.
  runtime.add_component(
      "mavi::Simulator", "sim",
      resolve("mavi::Simulator",
              {{"link", link},
               {"start_pose", std::vector<double>{14.0, 3.0, 0.0}},
               {"slip_linear", 0.0},
               {"slip_yaw", 0.0},
               {"camera_rate_hz", 0.0},
               {"lidar_link", std::string()},
               {"status_period_s", 0.0},
               {"realtime_priority", std::int64_t{mavi::testing::kDevicePriority}},
               {"seed", std::int64_t{3}}}));
  runtime.executor("control", ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
  runtime.add_component("mavi::Dcm", "dcm",
                        resolve("mavi::Dcm", {{"port", link}, {"torque_on_start", true}}),
                        "control");
  runtime.add_component("mavi::CollisionMonitor", "collision_monitor",
                        resolve("mavi::CollisionMonitor", {}), "control");
  runtime.add_component("mavi::Locomotion", "locomotion", resolve("mavi::Locomotion", {}),
                        "control");
  runtime.add_component("mavi::Manipulator", "manipulator", resolve("mavi::Manipulator", {}),
                        "control");
  ComponentContext& test = runtime.create_context("test");
  std::mutex mutex;
  std::vector<BaseSample> base;
  std::vector<ArmSample> arm;
  mavi_msgs::msg::ArmStatus status;
  auto truth_sub = test.create_subscription<nav_msgs::msg::Odometry>(
      "sim/ground_truth", Qos::reliable(10), [&](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        std::lock_guard<std::mutex> lock(mutex);
        base.push_back(
            {seconds_of(m->header()),
             std::hypot(m->twist().twist().linear().x(), m->twist().twist().linear().y()),
             m->twist().twist().angular().z(), m->pose().pose().position().x()});
      });
  auto arm_sub = test.create_subscription<sensor_msgs::msg::JointState>(
      "sim/arm_joints", Qos::reliable(10),
      [&](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
        ArmSample s{seconds_of(m->header()), {}};
        for (std::size_t j = 0; j < 6 && j < m->position().size(); ++j) s.q[j] = m->position()[j];
        std::lock_guard<std::mutex> lock(mutex);
        arm.push_back(s);
      });
  auto status_sub = test.create_subscription<mavi_msgs::msg::ArmStatus>(
      "arm/status", Qos::latched(1), [&](std::shared_ptr<const mavi_msgs::msg::ArmStatus> m) {
        std::lock_guard<std::mutex> lock(mutex);
        status = *m;
      });
  auto estop = test.create_publisher(commands_emergency_stop("the test"));
  auto joint_goal =
      test.create_publisher<sensor_msgs::msg::JointState>("arm/joint_goal", Qos::reliable(10));
  // Teleop as mavi_drive sends it, 20 Hz, from before the stop to the end.
  auto cmd = test.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", Qos::reliable(10));
  std::atomic<bool> driving{false};
  test.create_timer(50ms, [&] {
    geometry_msgs::msg::Twist t;
    if (driving) t.linear().x(0.3);
    cmd->publish(std::move(t));
  });
  runtime.start();
  auto now = [&] { return to_seconds(test.now().time_since_epoch()); };
  auto emergency_stop = [&](bool engaged) {
    std_msgs::msg::Bool m;
    m.data(engaged);
    estop->publish(std::move(m));
  };
  // Start-up: the DCM scans and configures the bus, torque comes on.
  std::this_thread::sleep_for(2s);
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_FALSE(base.empty());
    ASSERT_FALSE(arm.empty());
  }
  driving = true;
  std::this_thread::sleep_for(1s);  // 0.5 s to 0.3 m/s at 0.6 m/s²
  {
    sensor_msgs::msg::JointState g;
    g.name({"shoulder"});
    g.position({1.2});  // from 0: 0.5 s to 1 rad/s, then at 1 rad/s
    joint_goal->publish(std::move(g));
  }
  std::this_thread::sleep_for(700ms);
  double speed_before = 0, shoulder_before = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    speed_before = base.back().speed;
    shoulder_before = arm.back().q[1];
    ASSERT_EQ(status.state(), "moving") << status.result() << ": " << status.reason();
  }
  ASSERT_NEAR(speed_before, 0.3, 0.01);
  ASSERT_GT(shoulder_before, 0.2);
  ASSERT_LT(shoulder_before, 1.0) << "the arm must still be on its way";
  const double engaged = now();
  emergency_stop(true);
  std::this_thread::sleep_for(1500ms);  // teleop goes on all the while
  const double held_until = now();
  mavi_msgs::msg::ArmStatus held_status;
  std::vector<BaseSample> b;
  std::vector<ArmSample> a;
  {
    std::lock_guard<std::mutex> lock(mutex);
    held_status = status;
    b = base;
    a = arm;
  }
  emergency_stop(false);
  std::this_thread::sleep_for(1500ms);
  double speed_after = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    speed_after = base.back().speed;
  }
  runtime.stop();

  // The base: stopped from the first sample after which it stays under the band to held_until,
  // at rest from the first after which the speed is exactly zero.
  std::optional<double> base_stopped, base_at_rest, speed_at_200ms, x_engaged, x_held;
  for (const BaseSample& s : b) {
    if (s.t < engaged || s.t > held_until) continue;
    if (!x_engaged) x_engaged = s.x;
    x_held = s.x;
    if (!speed_at_200ms && s.t >= engaged + 0.2) speed_at_200ms = s.speed;
    const bool slow = s.speed < kStoppedSpeed && std::fabs(s.yaw_rate) < kStoppedYaw;
    if (!slow) base_stopped.reset();
    if (slow && !base_stopped) base_stopped = s.t - engaged;
    if (s.speed != 0 || s.yaw_rate != 0) base_at_rest.reset();
    if (s.speed == 0 && s.yaw_rate == 0 && !base_at_rest) base_at_rest = s.t - engaged;
  }
  // The arm: stopped from the first sample after which every joint stays within the band of its
  // final position.
  ASSERT_FALSE(a.empty());
  std::optional<std::array<double, 6>> final_q;
  for (auto s = a.rbegin(); s != a.rend(); ++s)
    if (s->t <= held_until) {
      final_q = s->q;
      break;
    }
  ASSERT_TRUE(final_q);
  std::optional<double> arm_stopped;
  double arm_drift = 0;  // the most any joint moved from 0.2 s after engaging to held_until
  for (const ArmSample& s : a) {
    if (s.t < engaged || s.t > held_until) continue;
    double off = 0;
    for (std::size_t j = 0; j < 6; ++j)
      off = std::max(off, std::fabs(s.q[j] - (*final_q)[j]) / (j == 0 ? 0.1 : 1.0));
    if (off >= kStoppedJoint) arm_stopped.reset();
    if (off < kStoppedJoint && !arm_stopped) arm_stopped = s.t - engaged;
    if (s.t > engaged + 0.2) arm_drift = std::max(arm_drift, off);
  }
  std::printf("estop_base_speed_before_m_s=%.3f\n", speed_before);
  std::printf("estop_base_stopped_s=%.3f (true speed < %.2f m/s)\n", base_stopped.value_or(-1),
              kStoppedSpeed);
  std::printf("estop_base_at_rest_s=%.3f (true speed 0)\n", base_at_rest.value_or(-1));
  std::printf("estop_base_speed_at_0.2s_m_s=%.4f\n", speed_at_200ms.value_or(-1));
  std::printf("estop_base_stop_distance_m=%.4f\n",
              x_held && x_engaged ? *x_held - *x_engaged : -1.0);
  std::printf("estop_arm_stopped_s=%.3f (joints within %.3f rad of their hold)\n",
              arm_stopped.value_or(-1), kStoppedJoint);
  std::printf("estop_arm_drift_after_0.2s_rad=%.4f\n", arm_drift);
  std::printf("estop_held_s=%.2f estop_base_speed_after_release_m_s=%.3f\n", held_until - engaged,
              speed_after);
  // Stopped, and stayed so for the rest of the 1.5 s with teleop still coming (the times are those
  // after which every sample to the end is within the band).
  ASSERT_TRUE(base_stopped) << "the base never stopped";
  EXPECT_LE(*base_stopped, 0.3);
  ASSERT_TRUE(base_at_rest) << "the base never came to rest";
  EXPECT_LE(*base_at_rest, 0.5);
  ASSERT_TRUE(speed_at_200ms);
  EXPECT_LT(*speed_at_200ms, 0.1 * 0.3) << "under a tenth of its speed by 0.2 s";
  EXPECT_LT(*x_held - *x_engaged, 0.04) << "0.3 m/s for 10 to 20 ms, the ramp, the servos' lag";
  ASSERT_TRUE(arm_stopped);
  EXPECT_LE(*arm_stopped, 0.45);
  EXPECT_LT(arm_drift, 0.03) << "what the arm's hold still moved after 0.2 s";
  EXPECT_EQ(held_status.state(), "holding");
  EXPECT_EQ(held_status.result(), "aborted");
  EXPECT_EQ(held_status.reason(), "emergency stop");
  EXPECT_GT(held_until - engaged, 1.4);
  // Released: the same teleop drives it again.
  EXPECT_NEAR(speed_after, 0.3, 0.01);
}

}  // namespace
