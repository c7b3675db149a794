// mavi::CollisionMonitor on a simulated clock, in one process: what it passes on, with which
// stamp, and how often; where it takes the laser's mount, the footprint and the ultrasonic sensors
// from; bad input. With mavi::Locomotion behind it, as the launch files assemble them, the
// commands that reach the wheels.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "sensor_msgs/msg/Range.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::collision_monitor {
namespace {

using namespace std::chrono_literals;

geometry_msgs::msg::Twist make(double vx, double vy, double wz) {
  geometry_msgs::msg::Twist m;
  m.linear().x(vx);
  m.linear().y(vy);
  m.angular().z(wz);
  return m;
}

double seconds(const builtin_interfaces::msg::Time& t) { return t.sec() + t.nanosec() * 1e-9; }

// A wall across the laser's x axis at `distance` ahead of it, as a 360-beam scan in `frame`.
sensor_msgs::msg::LaserScan wall_scan(double distance, Time now,
                                      const std::string& frame = "laser") {
  sensor_msgs::msg::LaserScan m;
  stamp(m.header(), now, frame);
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

geometry_msgs::msg::TransformStamped mount(const std::string& child, double x, double y,
                                           double yaw) {
  geometry_msgs::msg::TransformStamped t;
  t.header().frame_id("base_link");
  t.child_frame_id(child);
  t.transform().translation().x(x);
  t.transform().translation().y(y);
  t.transform().rotation().w(std::cos(yaw / 2));
  t.transform().rotation().z(std::sin(yaw / 2));
  return t;
}

// parent -> child at (x, y, z), turned by roll, pitch, yaw (about x, y, z; the URDF's rpy).
geometry_msgs::msg::TransformStamped link(const std::string& parent, const std::string& child,
                                          double x, double y, double z, double roll, double pitch,
                                          double yaw) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  geometry_msgs::msg::TransformStamped t;
  t.header().frame_id(parent);
  t.child_frame_id(child);
  t.transform().translation().x(x);
  t.transform().translation().y(y);
  t.transform().translation().z(z);
  t.transform().rotation().w(q.w());
  t.transform().rotation().x(q.x());
  t.transform().rotation().y(q.y());
  t.transform().rotation().z(q.z());
  return t;
}

// A copy of params/mavi.urdf with `edit` applied, written where the test may write.
std::string edited_urdf(const std::string& name,
                        const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(MAVI_ROBOT_URDF);
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  for (const auto& [from, to] : edits)
    for (std::size_t at = urdf.find(from); at != std::string::npos; at = urdf.find(from, at))
      urdf.replace(at, from.size(), to), at += to.size();
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << urdf;
  return path;
}

struct Checked {
  std::string source;
  double stamp_s, received_s, vx;
};

class MonitorOnSimClock : public ::testing::Test {
 protected:
  void TearDown() override {
    if (runtime) runtime->stop();
  }
  // A new process: the one built before is stopped and dropped with what the test held of it.
  void build(bool with_locomotion, const std::map<std::string, ParameterValue>& values = {}) {
    if (runtime) runtime->stop();
    outputs.clear();
    goals.reset();
    monitor_state.reset();
    twist.reset(), navigation.reset(), stamped.reset(), scan.reset(), tf_static.reset();
    us0.reset(), us3.reset();
    runtime.reset();
    checked.clear();
    last = {};
    state.clear();
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    options.clock = clock;
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::CollisionMonitor");
    runtime->add_component("mavi::CollisionMonitor", "collision_monitor",
                           Parameters(type.description.parameters, values, "test"));
    if (with_locomotion) {
      const auto& loco = ComponentRegistry::instance().get("mavi::Locomotion");
      runtime->add_component("mavi::Locomotion", "locomotion",
                             Parameters(loco.description.parameters, {}, "test"));
    }
    auto& ctx = runtime->create_context("test");
    twist = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", Qos::reliable(10));
    navigation =
        ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel/navigation", Qos::reliable(10));
    stamped = ctx.create_publisher<geometry_msgs::msg::TwistStamped>("cmd_vel_stamped",
                                                                     Qos::reliable(10));
    scan = ctx.create_publisher<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data());
    tf_static = ctx.create_publisher<tf2_msgs::msg::TFMessage>("tf_static", Qos::latched(10));
    us0 = ctx.create_publisher<sensor_msgs::msg::Range>("range/ultrasonic_0", Qos::sensor_data());
    us3 = ctx.create_publisher<sensor_msgs::msg::Range>("range/ultrasonic_3", Qos::sensor_data());
    for (const char* source : {"safety", "teleop", "navigation"}) {
      outputs.push_back(ctx.create_subscription<geometry_msgs::msg::TwistStamped>(
          std::string("cmd_vel_checked/") + source, Qos::reliable(100),
          [this, source](std::shared_ptr<const geometry_msgs::msg::TwistStamped> m) {
            checked.push_back({source, seconds(m->header().stamp()), t(), m->twist().linear().x()});
          }));
    }
    goals = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(100),
        [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) { last = *m; });
    monitor_state = ctx.create_subscription<std_msgs::msg::String>(
        "collision_monitor/state", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::String> m) { state = m->data(); });
    runtime->start(false);
  }
  double t() const { return to_seconds(clock->now().time_since_epoch()); }
  void laser_at_base_link() {
    tf2_msgs::msg::TFMessage m;
    m.transforms().push_back(mount("laser", 0, 0, 0));
    tf_static->publish(m);
    runtime->spin_some();
  }
  // Runs the clock to `until`: a scan of a wall at `wall` (none: no scan) every 100 ms and
  // `command` on `to` (none: nothing) every 20 ms.
  void run(double until, std::optional<double> wall,
           std::optional<geometry_msgs::msg::Twist> command = std::nullopt,
           Publisher<geometry_msgs::msg::Twist>* to = nullptr) {
    while (t() < until - 1e-9) {
      if (wall && std::lround(t() * 1000) % 100 == 0) scan->publish(wall_scan(*wall, clock->now()));
      if (command && std::lround(t() * 1000) % 20 == 0) (to ? to : twist.get())->publish(*command);
      clock->advance(1ms);
      runtime->spin_some();
    }
  }
  double fastest_wheel() const {
    double m = 0;
    for (double v : last.velocity()) m = std::max(m, std::fabs(v));
    return m;
  }
  std::vector<Checked> checked_of(const std::string& source) const {
    std::vector<Checked> out;
    for (const auto& c : checked)
      if (c.source == source) out.push_back(c);
    return out;
  }
  Diagnostics::Report report() const {
    for (const ComponentContext* c : runtime->contexts())
      if (c->name() == "collision_monitor") return c->diagnostics().report();
    return {};
  }
  // What the context of the component `name` created.
  std::vector<Endpoint> endpoints(const std::string& name) const {
    for (const ComponentContext* c : runtime->contexts())
      if (c->name() == name) return c->endpoints();
    return {};
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(time_from_ns(1'000'000'000));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<geometry_msgs::msg::Twist>> twist, navigation;
  std::shared_ptr<Publisher<geometry_msgs::msg::TwistStamped>> stamped;
  std::shared_ptr<Publisher<sensor_msgs::msg::LaserScan>> scan;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_static;
  std::shared_ptr<Publisher<sensor_msgs::msg::Range>> us0, us3;
  std::vector<std::shared_ptr<Subscription<geometry_msgs::msg::TwistStamped>>> outputs;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> goals;
  std::shared_ptr<Subscription<std_msgs::msg::String>> monitor_state;
  std::vector<Checked> checked;
  mavi_msgs::msg::JointCommand last;
  std::string state;
};

// Moved with the monitor from locomotion's tests; the same figures, now through both components.
TEST_F(MonitorOnSimClock, TheCollisionMonitorStopsATeleopCommandDrivingIntoAWall) {
  build(true);
  laser_at_base_link();
  // Far away: the command goes through (0.3 m/s forward: 3.95 rad/s per wheel).
  run(t() + 2.0, 3.0, make(0.3, 0, 0));
  EXPECT_NEAR(fastest_wheel(), 0.3 / 0.076, 0.01);
  EXPECT_EQ(state, "free");
  // 0.36 m ahead: inside the stop zone (0.33 + 0.05): the teleop command is stopped, and why.
  run(t() + 1.0, 0.36, make(0.3, 0, 0));
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_EQ(state.rfind("stop", 0), 0u) << state;
  EXPECT_NE(state.find("lidar"), std::string::npos) << state;
  // Backing away is let through, slowly.
  run(t() + 1.0, 0.36, make(-0.3, 0, 0));
  EXPECT_GT(fastest_wheel(), 0.5);
  EXPECT_LT(fastest_wheel(), 0.3 / 0.076);
  // A lidar that falls silent stops the base.
  run(t() + 1.0, std::nullopt, make(-0.3, 0, 0));
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_NE(state.find("blind"), std::string::npos) << state;
  EXPECT_GE(std::stod(report().values.at("stops")), 2.0);
}

// Each command goes out when it arrives, and again at rate_hz while its source's timeout lasts,
// always with the stamp of its arrival: re-checked against the newest obstacles, never made to
// live longer.
TEST_F(MonitorOnSimClock, ACommandIsCheckedAgainAtRateWithItsArrivalStampWhileItLives) {
  build(false);
  laser_at_base_link();
  run(t() + 0.5, 3.0);
  const double arrival = t();
  twist->publish(make(0.3, 0, 0));
  runtime->spin_some();
  ASSERT_EQ(checked_of("teleop").size(), 1u) << "checked as it arrives";
  EXPECT_DOUBLE_EQ(checked_of("teleop")[0].stamp_s, arrival);
  EXPECT_DOUBLE_EQ(checked_of("teleop")[0].vx, 0.3);
  run(arrival + 0.5, 3.0);
  const auto out = checked_of("teleop");
  EXPECT_GE(out.size(), 20u);  // teleop lives 0.2 s, checked at 100 Hz
  EXPECT_LE(out.size(), 23u);
  for (const auto& c : out) {
    EXPECT_DOUBLE_EQ(c.stamp_s, arrival);
    EXPECT_LE(c.received_s - arrival, 0.2 + 1e-9) << "none after the source's timeout";
  }
  EXPECT_TRUE(checked_of("navigation").empty());
  // A wall comes within the stop zone while a command lives: its next check stops it, under the
  // same stamp.
  const double second = t();
  twist->publish(make(0.3, 0, 0));
  runtime->spin_some();
  run(second + 0.05, 3.0);
  EXPECT_DOUBLE_EQ(checked_of("teleop").back().vx, 0.3);
  scan->publish(wall_scan(0.36, clock->now()));
  run(second + 0.07, std::nullopt);
  EXPECT_DOUBLE_EQ(checked_of("teleop").back().vx, 0.0);
  EXPECT_DOUBLE_EQ(checked_of("teleop").back().stamp_s, second);
}

// Each source has its own output (the list: params/command_sources.yaml); cmd_vel_stamped feeds
// the default source; the state is that of the command locomotion's mux picks.
TEST_F(MonitorOnSimClock, SourcesKeepTheirOwnOutputsAndTheStateIsTheActiveSources) {
  build(true);
  laser_at_base_link();
  // Navigation drives into the wall; teleop (priority 50 over 10) holds the base still: free.
  auto both = [&](double until) {
    while (t() < until - 1e-9) {
      if (std::lround(t() * 1000) % 100 == 0) scan->publish(wall_scan(0.36, clock->now()));
      if (std::lround(t() * 1000) % 20 == 0) {
        navigation->publish(make(0.3, 0, 0));
        geometry_msgs::msg::TwistStamped m;
        stamp(m.header(), clock->now(), "base_link");
        m.twist(make(0, 0, 0));
        stamped->publish(m);
      }
      clock->advance(1ms);
      runtime->spin_some();
    }
  };
  both(t() + 1.0);
  EXPECT_EQ(state, "free");
  EXPECT_FALSE(checked_of("navigation").empty());
  EXPECT_EQ(checked_of("navigation").back().vx, 0.0) << "stopped on its own output";
  EXPECT_FALSE(checked_of("teleop").empty()) << "cmd_vel_stamped is teleop's";
  EXPECT_TRUE(checked_of("safety").empty());
  EXPECT_EQ(fastest_wheel(), 0.0);
  // Teleop lets go: navigation's command is the active one, and it is stopped.
  run(t() + 0.5, 0.36, make(0.3, 0, 0), navigation.get());
  EXPECT_EQ(state.rfind("stop", 0), 0u) << state;
  EXPECT_EQ(fastest_wheel(), 0.0);
}

// The robot state publisher puts every fixed child of base_link on tf_static; the laser's mount
// is the transform to the scan's own frame, wherever it is in the message.
TEST_F(MonitorOnSimClock, TheLaserMountIsTheTransformToTheScansFrame) {
  build(false);
  tf2_msgs::msg::TFMessage all;
  for (int n = 0; n < 12; ++n) {
    const double a = n * M_PI / 6;
    all.transforms().push_back(
        mount("ultrasonic_" + std::to_string(n), 0.3 * std::cos(a), 0.3 * std::sin(a), a));
  }
  all.transforms().push_back(mount("body_imu_link", 0, 0, 0));
  all.transforms().push_back(mount("laser", 0.15, 0, 0));
  all.transforms().push_back(mount("arm_base_link", 0.12, 0, 0));
  all.transforms().push_back(mount("rear_camera", -0.3, 0, M_PI));  // after the laser
  tf_static->publish(all);
  runtime->spin_some();
  // 0.20 m ahead of the laser is 0.35 m ahead of base_link: in the stop zone. (Seen from the rear
  // camera's mount, the last base_link child, it would be 0.17 m behind the base: free ahead.)
  run(t() + 0.5, 0.20, make(0.3, 0, 0));
  EXPECT_EQ(state.rfind("stop: obstacle at (0.35,", 0), 0u) << state;
  EXPECT_EQ(checked_of("teleop").back().vx, 0.0);
  // Scans in a frame with no transform from base_link are not used: nothing seen (and within the
  // scan timeout, not missed either: ACommandStopsWhenTheScansCannotBePlaced).
  build(false);
  laser_at_base_link();
  for (int i = 0; i < 20; ++i) {
    scan->publish(wall_scan(0.20, clock->now(), "other_laser"));
    twist->publish(make(0.3, 0, 0));
    clock->advance(20ms);
    runtime->spin_some();
  }
  EXPECT_EQ(state, "free");
  EXPECT_DOUBLE_EQ(checked_of("teleop").back().vx, 0.3);
}

// The laser's frame need not be a child of base_link: its mount is composed through the fixed
// frames between, as tf would. A mast at (0.05, 0), turned left, holds a bracket 0.1 m to its
// right and turned back: the laser sits 0.15 m ahead of base_link, looking forward.
TEST_F(MonitorOnSimClock, AScanBelowAnIntermediateFrameIsPlacedThroughIt) {
  build(false);
  tf2_msgs::msg::TFMessage m;
  m.transforms().push_back(link("base_link", "mast", 0.05, 0, 0.2, 0, 0, M_PI / 2));
  m.transforms().push_back(link("mast", "laser_bracket", 0, -0.1, 0.05, 0, 0, 0));
  m.transforms().push_back(link("laser_bracket", "laser", 0, 0, 0.05, 0, 0, -M_PI / 2));
  tf_static->publish(m);
  runtime->spin_some();
  // 0.20 m ahead of the laser is 0.35 m ahead of base_link: in the stop zone. (The mast's offset
  // added unturned would put the laser at (0.05, -0.1) and the wall inside the base: free.)
  run(t() + 0.5, 0.20, make(0.3, 0, 0));
  EXPECT_EQ(state.rfind("stop: obstacle at (0.35,", 0), 0u) << state;
  EXPECT_EQ(checked_of("teleop").back().vx, 0.0);
  // 1 m ahead of it: free.
  run(t() + 0.5, 1.0, make(0.3, 0, 0));
  EXPECT_EQ(state, "free");
  EXPECT_DOUBLE_EQ(checked_of("teleop").back().vx, 0.3);
}

// Scans that come but cannot be placed (their frame is not on tf_static) leave the base as blind
// as a silent lidar: within the scan timeout the command passes, after it a moving command stops
// and the state says why; when the mount comes, the scans count again.
TEST_F(MonitorOnSimClock, ACommandStopsWhenTheScansCannotBePlaced) {
  auto scans_in = [&](const std::string& frame, double until, double wall) {
    while (t() < until - 1e-9) {
      if (std::lround(t() * 1000) % 100 == 0) scan->publish(wall_scan(wall, clock->now(), frame));
      if (std::lround(t() * 1000) % 20 == 0) twist->publish(make(0.3, 0, 0));
      clock->advance(1ms);
      runtime->spin_some();
    }
  };
  build(false);
  laser_at_base_link();  // a mount, but for another frame
  const double first = t();
  scans_in("other_laser", first + 0.45, 3.0);
  EXPECT_EQ(state, "free");
  EXPECT_DOUBLE_EQ(checked_of("teleop").back().vx, 0.3);
  scans_in("other_laser", first + 1.0, 3.0);
  EXPECT_EQ(state,
            "stop: scans in frame 'other_laser' cannot be placed in base_link (no base_link -> "
            "other_laser on tf_static): the base is blind");
  EXPECT_EQ(checked_of("teleop").back().vx, 0.0);
  // Standing still is not stopped.
  run(t() + 0.1, std::nullopt, make(0, 0, 0));
  EXPECT_EQ(state, "free");
  // Its mount comes: the scans are placed, the wall far ahead, the command passes again.
  tf2_msgs::msg::TFMessage m;
  m.transforms().push_back(mount("other_laser", 0.1, 0, 0));
  tf_static->publish(m);
  runtime->spin_some();
  scans_in("other_laser", t() + 0.3, 3.0);
  EXPECT_EQ(state, "free");
  EXPECT_DOUBLE_EQ(checked_of("teleop").back().vx, 0.3);
}

// A laser tilted, or upside down (its scan would be mirrored: the wall ahead seen behind), is
// refused: its scans are not used, and after the scan timeout the base is blind, saying why. A
// level laser below a tilted bracket that tilts it back is accepted: the composed mount counts.
TEST_F(MonitorOnSimClock, ATiltedOrUpsideDownLaserIsRefused) {
  for (const auto& [roll, pitch] : {std::pair{M_PI, 0.0}, std::pair{0.0, 0.2}}) {
    build(false);
    tf2_msgs::msg::TFMessage m;
    m.transforms().push_back(link("base_link", "laser", 0.15, 0, 0.3, roll, pitch, 0));
    tf_static->publish(m);
    runtime->spin_some();
    run(t() + 0.3, 0.20, make(0.3, 0, 0));
    EXPECT_EQ(state, "free") << "not used: the wall 0.20 m ahead is not seen";
    run(t() + 0.5, 0.20, make(0.3, 0, 0));
    EXPECT_EQ(state.rfind("stop: scans in frame 'laser' cannot be placed in base_link (its mount "
                          "leans " +
                              std::string(roll ? "3.142" : "0.200") + " rad",
                          0),
              0u)
        << state;
    EXPECT_NE(state.find("the base is blind"), std::string::npos) << state;
    EXPECT_EQ(checked_of("teleop").back().vx, 0.0);
  }
  build(false);
  tf2_msgs::msg::TFMessage m;
  m.transforms().push_back(link("base_link", "bracket", 0.15, 0, 0.4, M_PI, 0, 0));
  m.transforms().push_back(link("bracket", "laser", 0, 0, 0.1, M_PI, 0, 0));
  tf_static->publish(m);
  runtime->spin_some();
  run(t() + 0.5, 0.20, make(0.3, 0, 0));
  EXPECT_EQ(state.rfind("stop: obstacle at (0.35,", 0), 0u) << state;
}

// The footprint and the ultrasonic sensors are the robot description's: a base 1.00 m long, and
// only ultrasonic_0 (ultrasonic_1 renamed: the numbering stops there).
TEST_F(MonitorOnSimClock, TheFootprintAndTheUltrasonicSensorsComeFromTheRobotDescription) {
  const std::string urdf =
      edited_urdf("monitor_test_long_base.urdf",
                  {{"box size=\"0.66 0.60 0.22\"", "box size=\"1.00 0.60 0.22\""},
                   {"\"ultrasonic_1\"", "\"sonar_1\""}});
  // A wall 0.53 m ahead: 0.20 m from MAVI's front (free at 0.1 m/s), 0.03 m from a 1.00 m base's.
  build(false);
  laser_at_base_link();
  run(t() + 0.5, 0.53, make(0.1, 0, 0));
  EXPECT_EQ(state, "free");
  build(false, {{"urdf_file", urdf}});
  laser_at_base_link();
  run(t() + 0.5, 0.53, make(0.1, 0, 0));
  EXPECT_EQ(state.rfind("stop", 0), 0u) << state;
  // An echo 0.05 m in front of ultrasonic_0 stops a forward command; ultrasonic_3 is not on this
  // robot, so what comes on its topic does not count.
  build(false, {{"urdf_file", edited_urdf("monitor_test_one_sonar.urdf",
                                          {{"\"ultrasonic_1\"", "\"sonar_1\""}})}});
  sensor_msgs::msg::Range echo;
  echo.field_of_view(0.52f);
  echo.min_range(0.02f);
  echo.max_range(5.0f);
  echo.range(0.05f);
  for (int i = 0; i < 25; ++i) {
    us3->publish(echo);
    twist->publish(make(0, 0.1, 0));  // to the left, towards ultrasonic_3's side
    clock->advance(20ms);
    runtime->spin_some();
  }
  EXPECT_EQ(state, "free");
  for (int i = 0; i < 25; ++i) {
    us0->publish(echo);
    twist->publish(make(0.1, 0, 0));
    clock->advance(20ms);
    runtime->spin_some();
  }
  EXPECT_EQ(state.rfind("stop", 0), 0u) << state;
  EXPECT_NE(state.find("ultrasonic_0"), std::string::npos) << state;
}

TEST_F(MonitorOnSimClock, NanAndStaleStampedCommandsAreDroppedAndCounted) {
  build(true);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  run(t() + 1.0, std::nullopt, make(nan, 0, 0));
  EXPECT_TRUE(checked.empty()) << "never passed on";
  EXPECT_GT(std::stod(report().values.at("rejected_commands")), 10.0);
  geometry_msgs::msg::TwistStamped old;
  stamp(old.header(), clock->now() - 2s, "base_link");
  old.twist(make(0.3, 0, 0));
  for (int i = 0; i < 50; ++i) {
    stamped->publish(old);
    clock->advance(10ms);
    runtime->spin_some();
  }
  EXPECT_TRUE(checked.empty());
  EXPECT_EQ(fastest_wheel(), 0.0);
  EXPECT_GE(std::stod(report().values.at("stale_stamped_commands")), 45.0);
}

// describe() is what runs: every endpoint the monitor creates is a port its description lists,
// and every port it lists is created: with the default topics (and locomotion's too, behind it as
// in the launch files), and with input_topic and output_topic of their own.
TEST_F(MonitorOnSimClock, ItCreatesExactlyTheTopicsItDescribes) {
  const auto& description = ComponentRegistry::instance().get("mavi::CollisionMonitor").description;
  const auto topics = [this](const std::string& type) {
    std::vector<std::string> out;
    for (const Endpoint& e : endpoints("collision_monitor"))
      if (e.type == type) out.push_back(e.topic);
    return out;
  };
  build(true);
  ASSERT_FALSE(endpoints("collision_monitor").empty());
  EXPECT_EQ(endpoint_mismatches(description, endpoints("collision_monitor"), true),
            std::vector<std::string>{});
  EXPECT_EQ(endpoint_mismatches(ComponentRegistry::instance().get("mavi::Locomotion").description,
                                endpoints("locomotion"), true),
            std::vector<std::string>{});
  EXPECT_EQ(topics("geometry_msgs/msg/Twist"),
            (std::vector<std::string>{"cmd_vel/safety", "cmd_vel/teleop", "cmd_vel/navigation",
                                      "cmd_vel"}));
  EXPECT_EQ(topics("geometry_msgs/msg/TwistStamped"),
            (std::vector<std::string>{"cmd_vel_checked/safety", "cmd_vel_checked/teleop",
                                      "cmd_vel_checked/navigation", "cmd_vel_stamped"}));
  std::vector<std::string> ranges;
  for (int n = 0; n < 12; ++n) ranges.push_back("range/ultrasonic_" + std::to_string(n));
  EXPECT_EQ(topics("sensor_msgs/msg/Range"), ranges) << "the twelve of params/mavi.urdf";
  build(false, {{"input_topic", std::string("base/in")}, {"output_topic", std::string("out")}});
  EXPECT_EQ(endpoint_mismatches(description, endpoints("collision_monitor"), true),
            std::vector<std::string>{});
  EXPECT_EQ(
      topics("geometry_msgs/msg/TwistStamped"),
      (std::vector<std::string>{"out/safety", "out/teleop", "out/navigation", "base/in_stamped"}));
}

TEST_F(MonitorOnSimClock, BadSetUpIsAnErrorThatSaysWhat) {
  const auto& type = ComponentRegistry::instance().get("mavi::CollisionMonitor");
  auto error_of = [&](const std::map<std::string, ParameterValue>& values) -> std::string {
    RuntimeOptions options;
    options.enable_dds = false;
    options.clock = clock;
    Runtime r(options);
    try {
      r.add_component("mavi::CollisionMonitor", "collision_monitor",
                      Parameters(type.description.parameters, values, "test"));
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of({}), "");
  EXPECT_NE(error_of({{"urdf_file", std::string("/no/such.urdf")}}).find("/no/such.urdf"),
            std::string::npos);
  EXPECT_NE(error_of({{"sources_file", std::string("/no/such.yaml")}}).find("/no/such.yaml"),
            std::string::npos);
  EXPECT_NE(
      error_of({{"output_topic", std::string("cmd_vel")}}).find("input_topic and output_topic"),
      std::string::npos);
  const std::string no_box = edited_urdf(
      "monitor_test_no_footprint.urdf",
      {{"<collision><origin xyz=\"0 0 0.19\"/><geometry><box size=\"0.66 0.60 0.22\"/></geometry>"
        "</collision>",
        ""}});
  EXPECT_NE(error_of({{"urdf_file", no_box}}).find(no_box + ": no footprint"), std::string::npos)
      << error_of({{"urdf_file", no_box}});
  EXPECT_NE(error_of({{"stop_margin", 0.3}, {"slow_margin", 0.1}}).find("slow_margin"),
            std::string::npos);
}

}  // namespace
}  // namespace mavi::collision_monitor
