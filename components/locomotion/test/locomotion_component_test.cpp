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
    runtime->add_component("mavi::Locomotion", "locomotion",
                           Parameters(type.description.parameters, {{"enable_torque", false}}, "test"));
    auto& ctx = runtime->create_context("test");
    twist = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", Qos::reliable(10));
    safety = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel/safety", Qos::reliable(10));
    stamped = ctx.create_publisher<geometry_msgs::msg::TwistStamped>("cmd_vel_stamped", Qos::reliable(10));
    goals = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(100), [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) {
          last = *m;
          ++received;
        });
    runtime->start(false);
  }
  void TearDown() override { runtime->stop(); }
  double t() const { return to_seconds(clock->now().time_since_epoch()); }
  // Runs the clock to `until_s`, publishing `command` every 20 ms when given.
  void run_until(double until_s, std::optional<geometry_msgs::msg::Twist> command = std::nullopt) {
    while (t() < until_s - 1e-9) {
      if (command && std::lround(t() * 1000) % 20 == 0) twist->publish(*command);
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
  const double vx = 0.076 * (w[0] + w[1] + w[2] + w[3]) / 4, vy = 0.076 * (-w[0] + w[1] + w[2] - w[3]) / 4;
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
