// mavi::Locomotion on a simulated clock, in one process: the watchdog, limits, bad input and the
// mux, judged by the wheel goals it sends to the DCM. The test stands in for the collision
// monitor: it publishes the checked commands locomotion takes (cmd_vel_checked/<source>, stamped
// at their arrival). The monitor itself is tested in components/collision_monitor.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"

namespace mavi::locomotion {
namespace {

using namespace std::chrono_literals;

const std::vector<std::string> kWheels{"front_left_wheel", "front_right_wheel", "rear_left_wheel",
                                       "rear_right_wheel"};

geometry_msgs::msg::Twist make(double vx, double vy, double wz) {
  geometry_msgs::msg::Twist m;
  m.linear().x(vx);
  m.linear().y(vy);
  m.angular().z(wz);
  return m;
}

class LocomotionOnSimClock : public ::testing::Test {
 protected:
  void SetUp() override { build({}); }
  void TearDown() override {
    if (runtime) runtime->stop();
  }
  void build(const std::map<std::string, ParameterValue>& values) {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    options.clock = clock;
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::Locomotion");
    runtime->add_component("mavi::Locomotion", "locomotion",
                           Parameters(type.description.parameters, values, "test"));
    auto& ctx = runtime->create_context("test");
    teleop = ctx.create_publisher<geometry_msgs::msg::TwistStamped>("cmd_vel_checked/teleop",
                                                                    Qos::reliable(10));
    safety = ctx.create_publisher<geometry_msgs::msg::TwistStamped>("cmd_vel_checked/safety",
                                                                    Qos::reliable(10));
    goals = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(100),
        [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) {
          last = *m;
          ++received;
        });
    odom = ctx.create_subscription<nav_msgs::msg::Odometry>(
        "odom", Qos::reliable(10),
        [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) { last_odom = *m; });
    joints = ctx.create_publisher<sensor_msgs::msg::JointState>("joint_states", Qos::sensor_data());
    // Where users publish: the collision monitor's inputs, not locomotion's.
    cmd_vel = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", Qos::reliable(10));
    teleop_in =
        ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel/teleop", Qos::reliable(10));
    wheels_driven = ctx.create_publisher<std_msgs::msg::Bool>("dcm/wheels_driven", Qos::latched(1));
    estop = ctx.create_publisher<std_msgs::msg::Bool>(kEmergencyStopTopic, emergency_stop_qos());
    active = ctx.create_subscription<std_msgs::msg::String>(
        "locomotion/active_source", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::String> m) { active_source = m->data(); });
    runtime->start(false);
  }
  double t() const { return to_seconds(clock->now().time_since_epoch()); }
  // A checked command as the monitor sends it: stamped at its arrival (now, unless given).
  void send(Publisher<geometry_msgs::msg::TwistStamped>& to, const geometry_msgs::msg::Twist& c,
            std::optional<Time> arrival = std::nullopt) {
    geometry_msgs::msg::TwistStamped m;
    stamp(m.header(), arrival ? *arrival : clock->now(), "base_link");
    m.twist(c);
    to.publish(m);
  }
  // Runs the clock to `until_s`, sending `command` (teleop) every 20 ms when given, and the states
  // of the wheels in `reporting` every 10 ms (as the DCM would: each turning as last commanded).
  void run_until(double until_s, std::optional<geometry_msgs::msg::Twist> command = std::nullopt) {
    while (t() < until_s - 1e-9) {
      if (command && std::lround(t() * 1000) % 20 == 0) send(*teleop, *command);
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
  void driven(bool on) {
    std_msgs::msg::Bool m;
    m.data(on);
    wheels_driven->publish(m);
  }
  void emergency_stop(bool engaged) {
    std_msgs::msg::Bool m;
    m.data(engaged);
    estop->publish(m);
  }
  double fastest_wheel() const {
    double m = 0;
    for (double v : last.velocity()) m = std::max(m, std::fabs(v));
    return m;
  }
  Diagnostics::Report report() const {
    for (const ComponentContext* c : runtime->contexts()) {
      if (c->name() == "locomotion") return c->diagnostics().report();
    }
    return {};
  }
  // What locomotion's context created.
  std::vector<Endpoint> endpoints() const {
    for (const ComponentContext* c : runtime->contexts()) {
      if (c->name() == "locomotion") return c->endpoints();
    }
    return {};
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(time_from_ns(1'000'000'000));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<geometry_msgs::msg::TwistStamped>> teleop, safety;
  std::shared_ptr<Publisher<geometry_msgs::msg::Twist>> cmd_vel, teleop_in;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> goals;
  std::shared_ptr<Subscription<nav_msgs::msg::Odometry>> odom;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joints;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> wheels_driven, estop;
  std::shared_ptr<Subscription<std_msgs::msg::String>> active;
  std::string active_source;
  std::vector<std::string> reporting;  // wheels whose states run_until publishes
  mavi_msgs::msg::JointCommand last;
  nav_msgs::msg::Odometry last_odom;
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
  EXPECT_EQ(last.name(), kWheels);
}

// The monitor checks a command again at its own rate and sends it again each time, stamped when
// it arrived: the command lives for its source's timeout from that stamp, however often it comes.
TEST_F(LocomotionOnSimClock, ARepublishedCommandLivesOnlyForItsTimeoutFromItsStamp) {
  const Time arrival = clock->now();
  const double start = t();
  while (t() < start + 1.0) {  // the monitor's 100 Hz re-checks of one command, for a second
    if (std::lround(t() * 1000) % 10 == 0) send(*teleop, make(0.3, 0, 0), arrival);
    clock->advance(1ms);
    runtime->spin_some();
    if (t() > start + 0.05 && t() < start + 0.18) {
      EXPECT_GT(fastest_wheel(), 0.0) << "alive: within its 0.2 s, at " << t() - start;
    } else if (t() > start + 0.2 + 0.25 + 0.02) {  // its timeout and one deceleration
      ASSERT_EQ(fastest_wheel(), 0.0) << "dead, though it still comes, at " << t() - start;
    }
  }
  // A stamp ahead of this clock (another host's) counts from now: no longer than the timeout.
  send(*teleop, make(0.3, 0, 0), clock->now() + 5s);
  run_until(t() + 0.1);
  EXPECT_GT(fastest_wheel(), 0.0);
  run_until(t() + 0.1 + 0.25 + 0.05);
  EXPECT_EQ(fastest_wheel(), 0.0);
}

// A stamp ahead of this clock (the monitor on another host whose clock runs ahead), sent again
// and again by the monitor's re-checks: it counts from when it was first received here, so the
// re-checks do not keep it alive (counting each from its own arrival here would).
TEST_F(LocomotionOnSimClock, AStampAheadOfThisClockRepublishedStillLivesOnlyForItsTimeout) {
  const Time ahead = clock->now() + 5s;
  const double start = t();
  while (t() < start + 1.0) {
    if (std::lround(t() * 1000) % 10 == 0) send(*teleop, make(0.3, 0, 0), ahead);
    clock->advance(1ms);
    runtime->spin_some();
    if (t() > start + 0.05 && t() < start + 0.18) {
      EXPECT_GT(fastest_wheel(), 0.0) << "alive: within its 0.2 s, at " << t() - start;
    } else if (t() > start + 0.2 + 0.25 + 0.02) {
      ASSERT_EQ(fastest_wheel(), 0.0) << "dead, though it still comes, at " << t() - start;
    }
  }
}

// "Never on three wheels" is the DCM's rule: it holds every wheel at zero while one is not driven
// and says so on dcm/wheels_driven. Locomotion does not judge a wheel by its states: one left out
// of joint_states is completed from the other three in the odometry, and the base drives on until
// the DCM says a wheel is lost; then it stops at once and starts again from rest.
TEST_F(LocomotionOnSimClock, AWheelIsLostOnlyWhenTheDcmSaysSo) {
  const auto forward = make(0.3, 0, 0);  // 3.9 rad/s on every wheel
  reporting = kWheels;
  driven(true);
  run_until(t() + 2.0, forward);
  ASSERT_GT(fastest_wheel(), 3.5);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk);
  // The front-left wheel's state stops coming: locomotion drives on; the odometry takes the twist
  // from the other three.
  reporting = {kWheels[1], kWheels[2], kWheels[3]};
  run_until(t() + 1.0, forward);
  EXPECT_GT(fastest_wheel(), 3.5) << "the DCM has not said the wheel is lost";
  EXPECT_NEAR(last_odom.twist().twist().linear().x(), 0.3, 1e-3) << "completed from three";
  EXPECT_GT(std::stod(report().values.at("partial_joint_states")), 80.0);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk);
  // The DCM takes it out of the cycle: wheels_driven false. The ramp is held at rest at once.
  driven(false);
  run_until(t() + 0.02, forward);
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().level, Diagnostics::Level::kError);
  EXPECT_NE(report().message.find("does not drive every wheel"), std::string::npos)
      << report().message;
  // The bus lost altogether (no joint_states at all): the same, for as long as the DCM says.
  reporting.clear();
  run_until(t() + 1.0, forward);
  EXPECT_EQ(fastest_wheel(), 0.0) << "still commanded, still held";
  // All four back and driven: it drives again without a new command, from rest.
  reporting = kWheels;
  driven(true);
  run_until(t() + 0.05, forward);
  EXPECT_GT(fastest_wheel(), 0.0);
  EXPECT_LT(fastest_wheel(), 1.0) << "from rest, at the acceleration limit";
  run_until(t() + 1.0, forward);
  EXPECT_GT(fastest_wheel(), 3.5);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk);
}

// The DCM says not every wheel is driven (one in fault, or torque off): it holds the others
// still, and the base's own ramp starts again from rest once all are back.
TEST_F(LocomotionOnSimClock, TheBaseHoldsStillWhileTheDcmDoesNotDriveEveryWheel) {
  reporting = kWheels;
  const auto forward = make(0.3, 0, 0);
  driven(false);  // start-up: torque not on yet
  run_until(t() + 0.5, forward);
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().level, Diagnostics::Level::kOk) << "waiting for torque is no fault";
  driven(true);
  run_until(t() + 1.5, forward);
  ASSERT_GT(fastest_wheel(), 3.5);
  driven(false);
  run_until(t() + 0.02, forward);  // held at rest at once: the DCM holds the wheels anyway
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

// The emergency stop: the base ramps to rest at estop_deceleration (3 m/s²: 0.3 m/s in 0.1 s, not
// at the 1.2 m/s² of an ordinary stop, 0.25 s) and holds there, teleop commands still coming, for
// as long as it is engaged; only false releases it, and the base starts again from rest.
TEST_F(LocomotionOnSimClock, TheEmergencyStopHoldsTheBaseAtRestUntilReleased) {
  const auto forward = make(0.3, 0, 0);  // 3.95 rad/s on every wheel
  reporting = kWheels;
  run_until(t() + 1.5, forward);
  ASSERT_NEAR(fastest_wheel(), 0.3 / 0.076, 1e-9);
  EXPECT_EQ(active_source, "teleop");
  emergency_stop(true);
  const double engaged = t();
  run_until(engaged + 0.05, forward);
  EXPECT_GT(fastest_wheel(), 1.0) << "a ramp, not a jump to zero";
  EXPECT_LT(fastest_wheel(), 0.3 / 0.076 * 0.7) << "at 3 m/s², not the 1.2 m/s² of a stop";
  run_until(engaged + 0.1 + 0.01 + 2e-3, forward);  // the ramp and at most one cycle
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(active_source, "estop");
  // Held: teleop goes on for 10 s, the stop is engaged again (no change), nothing times out.
  for (int k = 0; k < 100; ++k) {
    if (k == 50) emergency_stop(true);
    run_until(t() + 0.1, forward);
    ASSERT_EQ(fastest_wheel(), 0.0) << "at " << t() - engaged << " s";
  }
  EXPECT_EQ(report().values.at("active_source"), "estop");
  // Released: the same command drives again, from rest at the acceleration limit (0.6 m/s²).
  emergency_stop(false);
  run_until(t() + 0.05, forward);
  EXPECT_GT(fastest_wheel(), 0.0);
  EXPECT_LT(fastest_wheel(), 0.6 * 0.07 / 0.076) << "from rest: not a jump back to speed";
  EXPECT_EQ(active_source, "teleop");
  run_until(t() + 1.0, forward);
  EXPECT_NEAR(fastest_wheel(), 0.3 / 0.076, 1e-9);
}

// Each axis at its own emergency deceleration: 0.8 rad/s (4.6 rad/s on the wheels) in 0.08 s at
// 10 rad/s², where an ordinary stop at 3 rad/s² takes 0.27 s.
TEST_F(LocomotionOnSimClock, TheEmergencyStopTurnsToRestAtItsYawDeceleration) {
  const auto turn = make(0, 0, 0.8);
  run_until(t() + 2.0, turn);
  ASSERT_NEAR(fastest_wheel(), 0.8 * (0.225 + 0.215) / 0.076, 1e-9);
  emergency_stop(true);
  const double engaged = t();
  run_until(engaged + 0.04, turn);
  EXPECT_GT(fastest_wheel(), 1.0);
  EXPECT_LT(fastest_wheel(), 0.5 * (0.225 + 0.215) / 0.076) << "0.8 - 10 x 0.03 rad/s at most";
  run_until(engaged + 0.08 + 0.01 + 2e-3, turn);
  EXPECT_EQ(fastest_wheel(), 0.0);
}

// A locomotion that starts while the stop is engaged holds from its first cycle: the latched value
// is there when it subscribes. And an emergency deceleration below the ordinary one is refused.
TEST_F(LocomotionOnSimClock, ALocomotionStartedDuringAnEmergencyStopHoldsTheBase) {
  runtime->stop();
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  options.clock = clock;
  runtime = std::make_unique<Runtime>(options);
  auto& ctx = runtime->create_context("test");
  estop = ctx.create_publisher<std_msgs::msg::Bool>(kEmergencyStopTopic, emergency_stop_qos());
  emergency_stop(true);
  const auto& type = ComponentRegistry::instance().get("mavi::Locomotion");
  runtime->add_component("mavi::Locomotion", "locomotion",
                         Parameters(type.description.parameters, {}, "test"));
  teleop = ctx.create_publisher<geometry_msgs::msg::TwistStamped>("cmd_vel_checked/teleop",
                                                                  Qos::reliable(10));
  goals = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
      "joint_commands", Qos::reliable(100),
      [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) {
        last = *m;
        ++received;
      });
  runtime->start(false);
  run_until(t() + 1.0, make(0.3, 0, 0));
  EXPECT_GT(received, 90u);
  EXPECT_EQ(fastest_wheel(), 0.0);
  emergency_stop(false);
  run_until(t() + 1.0, make(0.3, 0, 0));
  EXPECT_GT(fastest_wheel(), 3.0);

  try {
    Runtime r(options);
    r.add_component(
        "mavi::Locomotion", "slow_stop",
        Parameters(type.description.parameters,
                   {{"estop_deceleration", std::vector<double>{3.0, 1.0, 10.0}}}, "test"));
    ADD_FAILURE() << "an emergency stop slower than max_deceleration accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("estop_deceleration"), std::string::npos) << e.what();
  }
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

TEST_F(LocomotionOnSimClock, SafetyOverridesTeleop) {
  // Teleop drives; safety (priority 100) says stop: the base stops though teleop goes on.
  for (int i = 0; i < 100; ++i) {
    if (i % 2 == 0) send(*teleop, make(0.4, 0, 0));
    clock->advance(10ms);
    runtime->spin_some();
  }
  EXPECT_GT(fastest_wheel(), 1.0);
  for (int i = 0; i < 100; ++i) {
    if (i % 2 == 0) {
      send(*teleop, make(0.4, 0, 0));
      send(*safety, make(0, 0, 0));
    }
    clock->advance(10ms);
    runtime->spin_some();
  }
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().values.at("active_source"), "safety");
}

// Locomotion takes the collision monitor's outputs only: a launch that forgot the monitor leaves
// the base standing, whatever is published where users publish.
TEST_F(LocomotionOnSimClock, WithoutTheCollisionMonitorNothingDrivesTheBase) {
  for (int i = 0; i < 100; ++i) {
    cmd_vel->publish(make(0.3, 0, 0));
    teleop_in->publish(make(0.3, 0, 0));
    clock->advance(10ms);
    runtime->spin_some();
  }
  EXPECT_GT(received, 50u);
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(report().values.at("active_source"), "none");
  // What it subscribes, as created (its description names the checked commands by a placeholder).
  ASSERT_FALSE(endpoints().empty());
  for (const Endpoint& e : endpoints())
    if (e.direction == TopicDescription::Direction::kSubscribes) {
      EXPECT_NE(e.topic.rfind("cmd_vel/", 0), 0u) << e.topic;
      EXPECT_NE(e.topic, "cmd_vel");
      EXPECT_NE(e.topic, "cmd_vel_stamped");
    }
}

// describe() is what runs: every endpoint locomotion creates is a port its description lists, and
// every port it lists is created, with the defaults and with a command_topic of its own.
TEST_F(LocomotionOnSimClock, ItCreatesExactlyTheTopicsItDescribes) {
  const auto& description = ComponentRegistry::instance().get("mavi::Locomotion").description;
  ASSERT_FALSE(endpoints().empty());
  EXPECT_EQ(endpoint_mismatches(description, endpoints(), true), std::vector<std::string>{});
  bool checked_teleop = false;
  for (const Endpoint& e : endpoints()) checked_teleop |= e.topic == "cmd_vel_checked/teleop";
  EXPECT_TRUE(checked_teleop) << "the default name of the checked commands";
  runtime->stop();
  build({{"command_topic", std::string("base/checked")}});
  EXPECT_EQ(endpoint_mismatches(description, endpoints(), true), std::vector<std::string>{});
  std::vector<std::string> commands;
  for (const Endpoint& e : endpoints())
    if (e.type == "geometry_msgs/msg/TwistStamped") commands.push_back(e.topic);
  EXPECT_EQ(commands, (std::vector<std::string>{"base/checked/safety", "base/checked/teleop",
                                                "base/checked/navigation"}));
}

// The wheels are the robot description's: their joint names, radius and velocity limit. A URDF
// with wheels of 0.1 m instead of 0.076 m, renamed, limited to 3 rad/s.
TEST_F(LocomotionOnSimClock, TheWheelsComeFromTheRobotDescription) {
  std::ifstream in(MAVI_ROBOT_URDF);
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  auto replace_all = [&urdf](const std::string& from, const std::string& to) {
    for (std::size_t at = urdf.find(from); at != std::string::npos; at = urdf.find(from, at))
      urdf.replace(at, from.size(), to), at += to.size();
  };
  replace_all("radius=\"0.076\"", "radius=\"0.1\"");
  replace_all("velocity=\"5.0\" effort=\"8.0\"", "velocity=\"3.0\" effort=\"8.0\"");
  for (const auto& w : kWheels) replace_all("name=\"" + w + "\"", "name=\"big_" + w + "\"");
  const std::string path = ::testing::TempDir() + "/locomotion_test_big_wheels.urdf";
  std::ofstream(path) << urdf;
  runtime->stop();
  build({{"urdf_file", path}});
  run_until(t() + 2.0, make(0.2, 0, 0));
  ASSERT_EQ(last.name().size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(last.name()[k], "big_" + kWheels[k]);
    EXPECT_NEAR(last.velocity()[k], 0.2 / 0.1, 1e-9) << "0.2 m/s on wheels of 0.1 m";
  }
  run_until(t() + 2.0, make(0.5, 0, 0));
  EXPECT_NEAR(fastest_wheel(), 3.0, 1e-9) << "the joints' velocity limit";
  // The odometry reads the renamed wheels too.
  reporting = {"big_front_left_wheel", "big_front_right_wheel", "big_rear_left_wheel",
               "big_rear_right_wheel"};
  run_until(t() + 0.5, make(0.5, 0, 0));
  EXPECT_NEAR(last_odom.twist().twist().linear().x(), 0.3, 1e-9);
}

TEST_F(LocomotionOnSimClock, AMissingRobotDescriptionOrSourceTableIsAnErrorNamingIt) {
  runtime->stop();
  const auto& type = ComponentRegistry::instance().get("mavi::Locomotion");
  for (const char* key : {"urdf_file", "sources_file"}) {
    RuntimeOptions options;
    options.enable_dds = false;
    options.clock = clock;
    Runtime r(options);
    try {
      r.add_component(
          "mavi::Locomotion", "locomotion",
          Parameters(type.description.parameters, {{key, std::string("/no/such.file")}}, "test"));
      ADD_FAILURE() << key << ": no error";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("/no/such.file"), std::string::npos) << e.what();
    }
  }
  runtime.reset();
}

}  // namespace
}  // namespace mavi::locomotion
