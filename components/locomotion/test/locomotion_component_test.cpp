// mavi::Locomotion on a simulated clock, in one process: the watchdog, limits, bad input and the
// mux, judged by the wheel goals it sends to the DCM.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::locomotion {
namespace {

using namespace std::chrono_literals;

class LocomotionOnSimClock : public ::testing::Test {
 protected:
  void SetUp() override {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    options.clock = clock;
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::Locomotion");
    runtime->add_component(
        "mavi::Locomotion", "locomotion",
        Parameters(type.description.parameters, {{"enable_torque", false}}, "test"));
    auto& ctx = runtime->create_context("test");
    twist = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", Qos::reliable(10));
    safety = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel/safety", Qos::reliable(10));
    stamped = ctx.create_publisher<geometry_msgs::msg::TwistStamped>("cmd_vel_stamped",
                                                                     Qos::reliable(10));
    goals = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(100),
        [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) {
          last = *m;
          ++received;
        });
    scan = ctx.create_publisher<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data());
    joints = ctx.create_publisher<sensor_msgs::msg::JointState>("joint_states", Qos::sensor_data());
    wheels_driven = ctx.create_publisher<std_msgs::msg::Bool>("dcm/wheels_driven", Qos::latched(1));
    tf_static = ctx.create_publisher<tf2_msgs::msg::TFMessage>("tf_static", Qos::latched(10));
    monitor_state = ctx.create_subscription<std_msgs::msg::String>(
        "collision_monitor/state", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::String> m) { monitor = m->data(); });
    runtime->start(false);
  }
  void TearDown() override { runtime->stop(); }
  double t() const { return to_seconds(clock->now().time_since_epoch()); }
  // Runs the clock to `until_s`, publishing `command` every 20 ms when given, and the states of
  // the wheels in `reporting` every 10 ms (as the DCM would: each turning as last commanded).
  void run_until(double until_s, std::optional<geometry_msgs::msg::Twist> command = std::nullopt) {
    while (t() < until_s - 1e-9) {
      if (command && std::lround(t() * 1000) % 20 == 0) twist->publish(*command);
      if (!reporting.empty() && std::lround(t() * 1000) % 10 == 0) {
        sensor_msgs::msg::JointState m;
        stamp(m.header(), clock->now(), "");
        for (const auto& name : reporting) {
          double velocity = 0;
          for (std::size_t i = 0; i < last.name().size() && i < last.velocity().size(); ++i)
            if (last.name()[i] == name) velocity = last.velocity()[i];
          m.name().push_back(name);
          m.velocity().push_back(velocity);
          m.effort().push_back(0.5);
          m.position().push_back(0);
        }
        joints->publish(m);
      }
      clock->advance(1ms);
      runtime->spin_some();
    }
  }
  double fastest_wheel() const {
    double m = 0;
    for (double v : last.velocity()) m = std::max(m, std::fabs(v));
    return m;
  }
  static geometry_msgs::msg::Twist make(double vx, double vy, double wz) {
    geometry_msgs::msg::Twist m;
    m.linear().x(vx);
    m.linear().y(vy);
    m.angular().z(wz);
    return m;
  }
  Diagnostics::Report report() const {
    for (const ComponentContext* c : runtime->contexts()) {
      if (c->name() == "locomotion") return c->diagnostics().report();
    }
    return {};
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(time_from_ns(1'000'000'000));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<geometry_msgs::msg::Twist>> twist, safety;
  std::shared_ptr<Publisher<geometry_msgs::msg::TwistStamped>> stamped;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> goals;
  std::shared_ptr<Publisher<sensor_msgs::msg::LaserScan>> scan;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joints;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> wheels_driven;
  std::vector<std::string> reporting;  // wheels whose states run_until publishes
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_static;
  std::shared_ptr<Subscription<std_msgs::msg::String>> monitor_state;
  std::string monitor;
  mavi_msgs::msg::JointCommand last;
  std::size_t received = 0;
};

TEST_F(LocomotionOnSimClock, WhenCommandsStopTheWheelsAreStillByTimeoutPlusOneDeceleration) {
  const double start = t();
  run_until(start + 2.0, make(0.5, 0.3, 1.0));
  ASSERT_GT(fastest_wheel(), 1.0);
  const double stopped_commanding = t();
  // Default limits: the slowest stop is yaw, 1.5 rad/s at 3 rad/s² = 0.5 s; the timeout is 0.2 s.
  run_until(stopped_commanding + 0.2 - 0.02);
  EXPECT_GT(fastest_wheel(), 1.0) << "still inside the timeout: the last command holds";
  run_until(stopped_commanding + 0.2 + 0.5 + 0.02);
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(last.mode(), mavi_msgs::msg::JointCommand_Constants::MODE_VELOCITY);
  EXPECT_EQ(last.name().size(), 4u);
}

// The DCM lost a wheel (out of the cycle until it answers a ping): on three wheels the base would
// go where nobody asked, so it stops; a reply lost now and then does not stop it.
TEST_F(LocomotionOnSimClock, AWheelWhoseStateStopsComingStopsTheBaseUntilItIsBack) {
  const std::vector<std::string> all{"front_left_wheel", "front_right_wheel", "rear_left_wheel",
                                     "rear_right_wheel"};
  const auto forward = make(0.3, 0, 0);  // 3.9 rad/s on every wheel; 0.25 s to stop at 1.2 m/s²
  reporting = all;
  run_until(t() + 2.0, forward);
  ASSERT_GT(fastest_wheel(), 3.5);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk);
  // One wheel left out for 0.08 s, under the 0.1 s timeout: it drives on.
  reporting = {all[1], all[2], all[3]};
  run_until(t() + 0.08, forward);
  reporting = all;
  run_until(t() + 0.05, forward);
  EXPECT_GT(fastest_wheel(), 3.5) << "a few lost replies do not stop the base";
  EXPECT_EQ(report().level, Diagnostics::Level::kOk);
  // Gone for good: stopped within the timeout and one deceleration, and it says which wheel.
  reporting = {all[1], all[2], all[3]};
  const double lost = t();
  run_until(lost + 0.1 + 0.25 + 0.03, forward);
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().level, Diagnostics::Level::kError);
  EXPECT_NE(report().message.find("front_left_wheel"), std::string::npos) << report().message;
  run_until(t() + 1.0, forward);
  EXPECT_EQ(fastest_wheel(), 0.0) << "still commanded, still one wheel short";
  // The bus lost altogether (no joint_states at all): the same.
  reporting.clear();
  run_until(t() + 0.5, forward);
  EXPECT_EQ(fastest_wheel(), 0.0);
  // All four back: it drives again, without a new command.
  reporting = all;
  run_until(t() + 1.0, forward);
  EXPECT_GT(fastest_wheel(), 3.5);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk);
}

// The DCM says not every wheel is driven (one in fault, or torque off): it holds the others
// still, and the base's own ramp starts again from rest once all are back.
TEST_F(LocomotionOnSimClock, TheBaseHoldsStillWhileTheDcmDoesNotDriveEveryWheel) {
  reporting = {"front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"};
  const auto forward = make(0.3, 0, 0);
  auto driven = [this](bool on) {
    std_msgs::msg::Bool m;
    m.data(on);
    wheels_driven->publish(m);
  };
  driven(false);  // start-up: torque not on yet
  run_until(t() + 0.5, forward);
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk) << "waiting for torque is no fault";
  driven(true);
  run_until(t() + 1.5, forward);
  ASSERT_GT(fastest_wheel(), 3.5);
  driven(false);
  run_until(t() + 0.25 + 0.03, forward);  // one deceleration from 0.3 m/s
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().level, Diagnostics::Level::kError);
  EXPECT_NE(report().message.find("does not drive every wheel"), std::string::npos)
      << report().message;
  driven(true);
  run_until(t() + 0.05, forward);
  EXPECT_GT(fastest_wheel(), 0.0);
  EXPECT_LT(fastest_wheel(), 1.0)
      << "from rest, at the acceleration limit: not a jump back to speed";
  run_until(t() + 1.0, forward);
  EXPECT_GT(fastest_wheel(), 3.5);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk);
}

// The wall ahead at `distance` from base_link, as a 360-beam scan of a laser at base_link.
sensor_msgs::msg::LaserScan wall_scan(double distance, Time now) {
  sensor_msgs::msg::LaserScan m;
  stamp(m.header(), now, "laser");
  m.angle_min(static_cast<float>(-M_PI));
  m.angle_increment(static_cast<float>(2 * M_PI / 360));
  m.range_min(0.15f);
  m.range_max(12.0f);
  std::vector<float> r(360);
  for (int i = 0; i < 360; ++i) {
    const double a = -M_PI + i * 2 * M_PI / 360;
    r[static_cast<std::size_t>(i)] =
        std::cos(a) > 0.05 ? static_cast<float>(std::min(distance / std::cos(a), 12.0))
                           : std::numeric_limits<float>::infinity();
  }
  m.ranges(r);
  return m;
}

TEST_F(LocomotionOnSimClock, TheCollisionMonitorStopsATeleopCommandDrivingIntoAWall) {
  tf2_msgs::msg::TFMessage mount;
  geometry_msgs::msg::TransformStamped laser;
  laser.header().frame_id("base_link");
  laser.child_frame_id("laser");
  laser.transform().rotation().w(1);
  mount.transforms().push_back(laser);
  tf_static->publish(mount);
  runtime->spin_some();
  auto run_with_wall = [&](double until, double distance,
                           const geometry_msgs::msg::Twist& command) {
    while (t() < until - 1e-9) {
      if (std::lround(t() * 1000) % 100 == 0) scan->publish(wall_scan(distance, clock->now()));
      if (std::lround(t() * 1000) % 20 == 0) twist->publish(command);
      clock->advance(1ms);
      runtime->spin_some();
    }
  };
  // Far away: the command goes through (0.3 m/s forward: 3.95 rad/s per wheel).
  run_with_wall(t() + 2.0, 3.0, make(0.3, 0, 0));
  EXPECT_NEAR(fastest_wheel(), 0.3 / 0.076, 0.01);
  EXPECT_EQ(monitor, "free");
  // 0.36 m ahead: inside the stop zone (0.33 + 0.05): the teleop command is stopped, and why.
  run_with_wall(t() + 1.0, 0.36, make(0.3, 0, 0));
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(monitor.rfind("stop", 0), 0u) << monitor;
  EXPECT_NE(monitor.find("lidar"), std::string::npos) << monitor;
  // Backing away is let through, slowly.
  run_with_wall(t() + 1.0, 0.36, make(-0.3, 0, 0));
  EXPECT_GT(fastest_wheel(), 0.5);
  EXPECT_LT(fastest_wheel(), 0.3 / 0.076);
  // A lidar that falls silent stops the base.
  run_until(t() + 1.0, make(-0.3, 0, 0));
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_NE(monitor.find("blind"), std::string::npos) << monitor;
}

TEST_F(LocomotionOnSimClock, NanIsRejectedAndHugeValuesAreLimitedWithTheirDirection) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  run_until(t() + 1.0, make(nan, 0, 0));
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_GT(std::stod(report().values.at("rejected_commands")), 10.0);
  run_until(t() + 3.0, make(1e6, 1e6, 0));
  // Scaled as a whole to the 0.4 m/s of the sideways limit, then all wheels to at most 5 rad/s:
  // still diagonal, at 45°.
  EXPECT_NEAR(fastest_wheel(), 5.0, 1e-9);
  const auto& w = last.velocity();
  const double vx = 0.076 * (w[0] + w[1] + w[2] + w[3]) / 4,
               vy = 0.076 * (-w[0] + w[1] + w[2] - w[3]) / 4;
  EXPECT_NEAR(vy / vx, 1.0, 1e-6) << "the direction of motion is kept";
}

TEST_F(LocomotionOnSimClock, StaleStampedCommandsAreDroppedAndSafetyOverridesTeleop) {
  geometry_msgs::msg::TwistStamped old;
  stamp(old.header(), clock->now() - 2s, "base_link");
  old.twist(make(0.3, 0, 0));
  for (int i = 0; i < 50; ++i) {
    stamped->publish(old);
    clock->advance(10ms);
    runtime->spin_some();
  }
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_GE(std::stod(report().values.at("stale_stamped_commands")), 45.0);
  // Teleop drives; safety (priority 100) says stop: the base stops though teleop goes on.
  for (int i = 0; i < 100; ++i) {
    if (i % 2 == 0) twist->publish(make(0.4, 0, 0));
    clock->advance(10ms);
    runtime->spin_some();
  }
  EXPECT_GT(fastest_wheel(), 1.0);
  for (int i = 0; i < 100; ++i) {
    if (i % 2 == 0) {
      twist->publish(make(0.4, 0, 0));
      safety->publish(make(0, 0, 0));
    }
    clock->advance(10ms);
    runtime->spin_some();
  }
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().values.at("active_source"), "safety");
}

}  // namespace
}  // namespace mavi::locomotion
