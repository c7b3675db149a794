// The whole driving stack on the simulated MAVI, in real time: mavi::Simulator (slip on),
// mavi::Dcm over the pty (torque on at start), mavi::CollisionMonitor and mavi::Locomotion, as
// params/sim.yaml assembles them. cmd_vel drives a 2 m square with a quarter turn at
// each corner, then a 2 m strafe; the odometry is compared with the ground truth at the end, with
// the IMU fused (the `odom` topic) and from the wheels alone (the controller's diagnostics).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <mutex>
#include <thread>

#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "realtime_priorities.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, "test");
}

TEST(SquareOdometry, square_odometry_FusedEstimateStaysWithinTwoPercentAndBeatsTheWheelsAlone) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const std::string link = "/tmp/mavi_square_" + std::to_string(getpid());
  // The study, facing east: the square and the strafe keep 0.45 m (the footprint's half diagonal,
  // which a quarter turn sweeps) from the desk, the bookshelf and the walls.
  const double x0 = 14.0, y0 = 3.0;
  runtime.add_component(
      "mavi::Simulator", "sim",
      resolve("mavi::Simulator",
              {{"link", link},
               {"start_pose", std::vector<double>{x0, y0, 0.0}},
               {"camera_rate_hz", 0.0},
               {"lidar_link", std::string()},
               {"status_period_s", 0.0},
               {"realtime_priority", std::int64_t{mavi::testing::kDevicePriority}},
               {"seed", std::int64_t{7}}}));
  runtime.executor("control", ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
  runtime.add_component("mavi::Dcm", "dcm",
                        resolve("mavi::Dcm", {{"port", link}, {"torque_on_start", true}}),
                        "control");
  runtime.add_component("mavi::CollisionMonitor", "collision_monitor",
                        resolve("mavi::CollisionMonitor", {}), "control");
  runtime.add_component("mavi::Locomotion", "locomotion", resolve("mavi::Locomotion", {}),
                        "control");
  ComponentContext& test = runtime.create_context("test");
  std::mutex mutex;
  nav_msgs::msg::Odometry odom, truth;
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
  auto cmd = test.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", Qos::reliable(10));
  // Still for a second (the gyro's bias is learnt), four sides of 2 m with a quarter turn after
  // each, then 2 m sideways. Driven as a person with a joystick would: on the odometry, each move
  // released early by what the base needs to stop (v²/2a at the deceleration limits), then waited
  // out until the base stands still.
  enum class Kind { kWait, kForward, kTurn, kStrafe };
  struct Move {
    Kind kind;
    double amount;  // s, m or rad
  };
  std::vector<Move> plan{{Kind::kWait, 1.5}};
  for (int side = 0; side < 4; ++side) {
    plan.push_back({Kind::kForward, 2.0});
    plan.push_back({Kind::kTurn, M_PI / 2});
  }
  plan.push_back({Kind::kStrafe, 2.0});
  plan.push_back({Kind::kWait, 1.0});
  std::size_t move = 0;
  double move_started = -1, start_x = 0, start_y = 0, start_yaw = 0, last_yaw = 0, turned = 0;
  bool released = false;
  std::atomic<bool> done{false};
  auto yaw_of = [](const nav_msgs::msg::Odometry& m) {
    return 2 * std::atan2(m.pose().pose().orientation().z(), m.pose().pose().orientation().w());
  };
  test.create_timer(20ms, [&] {
    const double now = to_seconds(test.now().time_since_epoch());
    nav_msgs::msg::Odometry o;
    {
      std::lock_guard<std::mutex> lock(mutex);
      o = odom;
    }
    const double x = o.pose().pose().position().x(), y = o.pose().pose().position().y(),
                 yaw = yaw_of(o);
    const double speed =
        std::hypot(o.twist().twist().linear().x(), o.twist().twist().linear().y()) +
        std::fabs(o.twist().twist().angular().z());
    if (move >= plan.size()) {
      done = true;
      return;
    }
    if (move_started < 0) {
      move_started = now, start_x = x, start_y = y, start_yaw = last_yaw = yaw, turned = 0,
      released = false;
    }
    turned += std::remainder(yaw - last_yaw, 2 * M_PI);
    last_yaw = yaw;
    const Move& m = plan[move];
    geometry_msgs::msg::Twist t;
    bool finished = false;
    if (m.kind == Kind::kWait) {
      finished = now - move_started >= m.amount;
    } else {
      const double progress =
          m.kind == Kind::kTurn ? std::fabs(turned) : std::hypot(x - start_x, y - start_y);
      const double stopping = m.kind == Kind::kTurn ? 1.0 * 1.0 / (2 * 3.0) : 0.4 * 0.4 / (2 * 1.2);
      if (!released && progress < m.amount - stopping) {
        if (m.kind == Kind::kForward) t.linear().x(0.4);
        if (m.kind == Kind::kStrafe) t.linear().y(0.4);
        if (m.kind == Kind::kTurn) t.angular().z(1.0);
      } else {
        released = true;
        finished = speed < 1e-3;
      }
    }
    cmd->publish(std::move(t));
    if (finished) {
      ++move;
      move_started = -1;
    }
  });
  runtime.start();
  while (!done) std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(300ms);
  Diagnostics::Report report;
  for (const ComponentContext* c : runtime.contexts()) {
    if (c->name() == "locomotion") report = c->diagnostics().report();
  }
  nav_msgs::msg::Odometry o, g;
  {
    std::lock_guard<std::mutex> lock(mutex);
    o = odom;
    g = truth;
  }
  runtime.stop();
  // odom starts at the robot's start pose, facing along map's x: the true pose in odom is the
  // true pose less the start.
  const double tx = g.pose().pose().position().x() - x0, ty = g.pose().pose().position().y() - y0;
  const double fused_error =
      std::hypot(o.pose().pose().position().x() - tx, o.pose().pose().position().y() - ty);
  const double wheels_error = std::hypot(std::stod(report.values.at("wheels_only_x")) - tx,
                                         std::stod(report.values.at("wheels_only_y")) - ty);
  const double distance = std::stod(report.values.at("distance_m"));
  std::cout << "square_odometry: travelled " << distance << " m; final error fused " << fused_error
            << " m (" << 100 * fused_error / distance << " %), wheels alone " << wheels_error
            << " m (" << 100 * wheels_error / distance << " %); truth at (" << tx << ", " << ty
            << ") in odom\n";
  EXPECT_GT(distance, 9.0);
  EXPECT_LE(fused_error, 0.02 * distance);
  EXPECT_LT(fused_error, wheels_error);
}

}  // namespace

namespace {

TEST(SquareOdometry, DrivingIntoAWallIsAStallThatStopsTheBase) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const std::string link = "/tmp/mavi_stall_" + std::to_string(getpid());
  // The west end of the corridor, facing the flat's west wall 0.6 m ahead of the bumper.
  runtime.add_component(
      "mavi::Simulator", "sim",
      resolve("mavi::Simulator",
              {{"link", link},
               {"start_pose", std::vector<double>{1.0, 7.25, M_PI}},
               {"camera_rate_hz", 0.0},
               {"lidar_link", std::string()},
               {"status_period_s", 0.0},
               {"realtime_priority", std::int64_t{mavi::testing::kDevicePriority}}}));
  runtime.executor("control", ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
  runtime.add_component("mavi::Dcm", "dcm",
                        resolve("mavi::Dcm", {{"port", link}, {"torque_on_start", true}}),
                        "control");
  // The collision monitor would stop the base short of the wall (the ultrasonic sensors see it):
  // left out, the test stands in for it and passes the command on unchecked, so that the wall is
  // reached and the stall detection, the last line of defence, is tested.
  runtime.add_component("mavi::Locomotion", "locomotion", resolve("mavi::Locomotion", {}),
                        "control");
  ComponentContext& test = runtime.create_context("test");
  std::atomic<bool> stalled{false};
  std::atomic<int> collisions{0};
  auto flag = test.create_subscription<std_msgs::msg::Bool>(
      "locomotion/stalled", Qos::latched(1),
      [&](std::shared_ptr<const std_msgs::msg::Bool> m) { stalled = m->data(); });
  auto truth = test.create_subscription<nav_msgs::msg::Odometry>(
      "sim/ground_truth", Qos::reliable(10), [&](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        if (m->pose().pose().position().x() < 0.7) ++collisions;
      });
  std::vector<double> wheel_goals;
  std::mutex mutex;
  auto goals = test.create_subscription<mavi_msgs::msg::JointCommand>(
      "joint_commands", Qos::reliable(100),
      [&](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) {
        std::lock_guard<std::mutex> lock(mutex);
        wheel_goals = m->velocity();
      });
  auto cmd = test.create_publisher<geometry_msgs::msg::TwistStamped>("cmd_vel_checked/teleop",
                                                                     Qos::reliable(10));
  test.create_timer(20ms, [&] {
    geometry_msgs::msg::TwistStamped t;
    stamp(t.header(), test.now(), "base_link");  // arrived now, as the monitor would stamp it
    t.twist().linear().x(0.3);                   // on and on: the user keeps pushing the stick
    cmd->publish(std::move(t));
  });
  runtime.start();
  for (int i = 0; i < 100 && !stalled; ++i) std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(stalled) << "10 s of pushing against the wall";
  std::this_thread::sleep_for(800ms);  // the base decelerates to a stop
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(wheel_goals.size(), 4u);
    for (double w : wheel_goals) EXPECT_EQ(w, 0.0) << "stalled, though the command goes on";
  }
  EXPECT_TRUE(stalled);
  EXPECT_GT(collisions.load(), 0) << "it did reach the wall";
  runtime.stop();
}

}  // namespace
