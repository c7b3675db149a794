// mavi::Locomotion — the holonomic base controller (library: mecanum_kinematics.hpp, odometry.hpp,
// command_mux.hpp, command_sources.hpp, velocity_limiter.hpp, yaw_fusion.hpp).
//
// Where its commands come from (the list of sources: params/command_sources.yaml, parameter
// sources_file, the one table this component and mavi::CollisionMonitor both read):
//
//   cmd_vel, cmd_vel_stamped, cmd_vel/<source> ─▶ mavi::CollisionMonitor
//        ─▶ cmd_vel_checked/<source> (TwistStamped, stamped at the command's arrival there)
//        ─▶ mavi::Locomotion: the mux picks the fresh command of the highest-priority source
//
// It subscribes <command_topic>/<source> (cmd_vel_checked/<source>) for every source and nothing
// else: a launch without the collision monitor does not drive the base (nothing arrives), and no
// command reaches the wheels unchecked. A source's command counts for its timeout from its stamp
// (the time it arrived at the monitor; a stamp ahead of this clock counts from when it was first
// received here), so the monitor's re-checks of it at its own rate never make it live longer. Also
// joint_states (the wheels), imu/body, dcm/wheels_driven and estop (the emergency stop,
// mavi/runtime/emergency_stop.hpp). Publishes joint_commands (the wheels' velocity goals, by joint
// name, to the DCM), odom (nav_msgs/Odometry odom -> base_link) and tf at rate_hz,
// locomotion/active_source and locomotion/stalled (latched, on change).
//
// The wheels are the robot description's (`urdf_file`): their joint names, radius, lx, ly and
// velocity limit (RobotDescription::wheel_base()).
//
// Every cycle: the mux picks the active command; none (its source timed out: the link dropped)
// or a stall means a target of zero, which the limiter reaches at the deceleration limits; the
// wheel speeds follow from the inverse kinematics, all scaled together if one would exceed the
// wheels' limit. "Never on three wheels" is the DCM's rule (it holds every wheel at zero while one
// is not driven); locomotion only follows it: while dcm/wheels_driven says false its ramp is held
// at rest, so that the base starts again from rest. Before the DCM has said anything, locomotion
// commands as usual: the DCM writes zero to every wheel until all four are driven, and a servo that
// hears nothing from the DCM stops by its own bus watchdog. Odometry integrates the measured wheel
// speeds (forward kinematics) with the yaw rate fused from the body IMU, on every joint_states
// message; a wheel left out of one is completed from the other three (complete_from_three).
//
// The emergency stop (estop true) overrides all of it: the target is zero whatever the mux says,
// reached at estop_deceleration, and the wheel goals stay zero until estop says false; then the
// ramp starts again from where it is (at rest) at the normal acceleration limits, towards the
// mux's command of then. locomotion/active_source says "estop" meanwhile.
#include <cmath>
#include <map>

#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/geometry/time_conversions.hpp"
#include "mavi/locomotion/command_mux.hpp"
#include "mavi/locomotion/command_sources.hpp"
#include "mavi/locomotion/mecanum_kinematics.hpp"
#include "mavi/locomotion/odometry.hpp"
#include "mavi/locomotion/velocity_limiter.hpp"
#include "mavi/locomotion/yaw_fusion.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "sensor_msgs/msg/Imu.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::locomotion {
namespace {

// Its topics, declared once: they create the endpoints and describe() lists them.
const auto kCommand = subscribes<geometry_msgs::msg::TwistStamped>(
    "<command_topic>/<source>", Qos::reliable(10), "any",
    "per source of sources_file: the collision monitor's outputs; counts for its timeout from its "
    "stamp");
const auto kJointStates = subscribes<sensor_msgs::msg::JointState>(
    "joint_states", Qos::sensor_data(), "100 Hz", "the wheels' velocities and currents");
const auto kWheelsDriven = subscribes<std_msgs::msg::Bool>(
    "dcm/wheels_driven", Qos::latched(1), "on change", "false holds the base still");
const auto kImu = subscribes<sensor_msgs::msg::Imu>(
    "imu/body", Qos::sensor_data(), "100 Hz", "yaw rate, fused into the odometry with use_imu");
const auto kEstop =
    obeys_emergency_stop("true: to rest at estop_deceleration, held there until false");
const auto kJointCommands = publishes<mavi_msgs::msg::JointCommand>(
    "joint_commands", Qos::reliable(10), "rate_hz", "wheel velocity goals");
const auto kOdom =
    publishes<nav_msgs::msg::Odometry>("odom", Qos::reliable(10), "rate_hz", "odom -> base_link");
const auto kTf =
    publishes<tf2_msgs::msg::TFMessage>("tf", Qos::reliable(100), "rate_hz", "odom -> base_link");
const auto kActiveSource = publishes<std_msgs::msg::String>(
    "locomotion/active_source", Qos::latched(1), "on change",
    "latched: the mux's choice, none, or estop while the emergency stop holds the base");
const auto kStalled = publishes<std_msgs::msg::Bool>(
    "locomotion/stalled", Qos::latched(1), "on change", "latched: the base is stopped by a stall");

}  // namespace

class LocomotionComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit LocomotionComponent(ComponentContext& context);
  void on_start() override;

 private:
  void command(const std::string& source, const geometry_msgs::msg::TwistStamped& m,
               const std::string& topic);
  void cycle();
  void on_joint_states(const sensor_msgs::msg::JointState& m);
  void set_stalled(bool stalled, const std::string& why);
  // Why the wheels hold the base still (empty: they do not).
  std::string wheels_hold() const;
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  const robot::WheelBase wheel_base_;
  MecanumGeometry geometry_;
  double max_wheel_speed_;
  CommandMux mux_;
  VelocityLimiter limiter_;
  VelocityLimiter emergency_;  // the same limits but the deceleration: estop_deceleration
  bool estop_ = false;         // estop: true engages, false releases; none received: released
  Odometry odometry_;
  Odometry wheels_only_;  // the same without the IMU, for comparison (diagnostics)
  YawRateFusion fusion_;
  bool use_imu_;
  double stall_current_a_, stall_time_s_;
  WheelSpeeds commanded_{};
  std::array<double, 4> stall_s_{};
  bool stalled_ = false;
  std::optional<bool> dcm_wheels_driven_;  // dcm/wheels_driven; none: no DCM says
  std::string hold_reported_;
  bool driven_once_ = false;  // the wheels have been driven: a hold from now on is a loss
  double idle_since_s_ = 0;
  std::string active_source_ = "none";
  // Per source: the stamp of its newest command and when that stamp was first received.
  struct FirstSeen {
    double stamp = -1, received = 0;
  };
  std::map<std::string, FirstSeen> first_seen_;
  std::optional<double> last_joint_stamp_s_;
  Twist2D last_wheel_twist_;
  std::uint64_t partial_joint_states_ = 0;
  double last_cycle_s_ = 0;
  std::uint64_t cycles_ = 0;

  std::shared_ptr<Publisher<mavi_msgs::msg::JointCommand>> wheel_commands_;
  std::shared_ptr<Publisher<nav_msgs::msg::Odometry>> odom_;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_;
  std::shared_ptr<Publisher<std_msgs::msg::String>> active_;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> stalled_pub_;
  std::vector<std::shared_ptr<Subscription<geometry_msgs::msg::TwistStamped>>> command_subs_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> joints_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> wheels_driven_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::Imu>> imu_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> estop_sub_;
};

ComponentDescription LocomotionComponent::describe() {
  ComponentDescription d;
  d.summary =
      "holonomic base: command mux, limits, watchdog, Mecanum kinematics, odometry fused with the "
      "IMU";
  d.parameters
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the wheels' joints, radius, base and limit"})
      .declare("sources_file", "command_sources.yaml",
               {.description = "the command sources (shared with mavi::CollisionMonitor)"})
      .declare("command_topic", "cmd_vel_checked",
               {.description = "commands on <it>/<source>: the collision monitor's outputs"})
      .declare("rate_hz", 100.0,
               {.unit = "Hz", .description = "control and odometry rate", .min = 10, .max = 1000})
      .declare("max_velocity", std::vector<double>{0.5, 0.4, 1.5},
               {.unit = "m/s, m/s, rad/s", .description = "x, y, yaw", .min = 0, .max = 5})
      .declare("max_acceleration", std::vector<double>{0.6, 0.6, 2.0},
               {.unit = "per s", .description = "x, y, yaw", .min = 0.01, .max = 20})
      .declare("max_deceleration", std::vector<double>{1.2, 1.2, 3.0},
               {.unit = "per s", .description = "x, y, yaw", .min = 0.01, .max = 40})
      // The emergency stop's ramp. 3 m/s² stops 0.3 m/s in 0.1 s (the top speed, 0.5 m/s, in
      // 0.17 s); 10 rad/s² is the same 3 m/s² at the wheels, 0.31 m from the centre, and stops
      // the top yaw rate, 1.5 rad/s, in 0.15 s. Not more: 0.3 g is about what Mecanum rollers
      // hold on an indoor floor, and a base whose wheels stand ly = 0.215 m off its centre line
      // tips sideways at a/g = ly / h, which 0.3 g stays below for a centre of mass up to 0.7 m.
      // The servos' own lag comes on top (tests/estop_sim_test.cpp measures the whole stop).
      .declare("estop_deceleration", std::vector<double>{3.0, 3.0, 10.0},
               {.unit = "per s",
                .description = "x, y, yaw, while the emergency stop is engaged (at least "
                               "max_deceleration)",
                .min = 0.01,
                .max = 40})
      .declare("use_imu", true, {.description = "fuse the body IMU's yaw rate into the odometry"})
      .declare("stall_current_a", 3.5,
               {.unit = "A",
                .description = "a wheel drawing this much without turning is stalled",
                .min = 0.1,
                .max = 10})
      .declare("stall_time_s", 0.3,
               {.unit = "s", .description = "for this long", .min = 0.02, .max = 5});
  d.topics = {kCommand.describe(), kJointStates.describe(), kWheelsDriven.describe(),
              kImu.describe(),     kEstop.describe(),       kJointCommands.describe(),
              kOdom.describe(),    kTf.describe(),          kActiveSource.describe(),
              kStalled.describe()};
  return d;
}

LocomotionComponent::LocomotionComponent(ComponentContext& context)
    : Component(context),
      wheel_base_([&] {
        const std::string urdf =
            find_params_file(params().get<std::string>("urdf_file"), "urdf_file");
        const robot::WheelBase w = robot::RobotDescription::load(urdf).wheel_base();
        if (!(w.max_wheel_velocity > 0))
          throw std::invalid_argument(urdf + ": the wheel joints (" + w.joints[0] +
                                      ", ...) have "
                                      "no velocity limit: the base needs one");
        return w;
      }()),
      geometry_{wheel_base_.wheel_radius, wheel_base_.lx, wheel_base_.ly},
      max_wheel_speed_(wheel_base_.max_wheel_velocity),
      mux_(load_command_sources(
               find_params_file(params().get<std::string>("sources_file"), "sources_file"))
               .sources),
      limiter_([&] {
        const auto v = params().get<std::vector<double>>("max_velocity");
        const auto a = params().get<std::vector<double>>("max_acceleration");
        const auto d = params().get<std::vector<double>>("max_deceleration");
        if (v.size() != 3 || a.size() != 3 || d.size() != 3)
          throw std::invalid_argument("max_velocity/acceleration/deceleration: [x, y, yaw]");
        return std::array<AxisLimits, 3>{AxisLimits{v[0], a[0], d[0]}, AxisLimits{v[1], a[1], d[1]},
                                         AxisLimits{v[2], a[2], d[2]}};
      }()),
      emergency_([&] {
        const auto v = params().get<std::vector<double>>("max_velocity");
        const auto a = params().get<std::vector<double>>("max_acceleration");
        const auto d = params().get<std::vector<double>>("max_deceleration");
        const auto e = params().get<std::vector<double>>("estop_deceleration");
        if (e.size() != 3) throw std::invalid_argument("estop_deceleration: [x, y, yaw]");
        for (std::size_t i = 0; i < 3; ++i) {
          // An emergency stop slower than an ordinary one would be no emergency stop.
          if (e[i] < d[i])
            throw std::invalid_argument("estop_deceleration " + std::to_string(e[i]) +
                                        " is below max_deceleration " + std::to_string(d[i]) +
                                        " (axis " + std::to_string(i) + " of x, y, yaw)");
        }
        return std::array<AxisLimits, 3>{AxisLimits{v[0], a[0], e[0]}, AxisLimits{v[1], a[1], e[1]},
                                         AxisLimits{v[2], a[2], e[2]}};
      }()),
      use_imu_(params().get<bool>("use_imu")),
      stall_current_a_(params().get<double>("stall_current_a")),
      stall_time_s_(params().get<double>("stall_time_s")) {
  wheel_commands_ = context.create_publisher(kJointCommands);
  odom_ = context.create_publisher(kOdom);
  tf_ = context.create_publisher(kTf);
  active_ = context.create_publisher(kActiveSource);
  stalled_pub_ = context.create_publisher(kStalled);
  const std::string prefix = params().get<std::string>("command_topic");
  for (const auto& s : mux_.sources()) {
    const std::string name = s.name, topic = prefix + "/" + s.name;
    command_subs_.push_back(context.create_subscription(
        kCommand,
        [this, name, topic](std::shared_ptr<const geometry_msgs::msg::TwistStamped> m) {
          command(name, *m, topic);
        },
        {prefix, name}));
  }
  wheels_driven_sub_ = context.create_subscription(
      kWheelsDriven,
      [this](std::shared_ptr<const std_msgs::msg::Bool> m) { dcm_wheels_driven_ = m->data(); });
  joints_sub_ = context.create_subscription(
      kJointStates,
      [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) { on_joint_states(*m); });
  estop_sub_ =
      context.create_subscription(kEstop, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
        if (m->data() == estop_) return;
        estop_ = m->data();
        if (estop_) {
          log().warn("emergency stop: the base stops and holds until it is released");
        } else {
          log().info("emergency stop released: the base follows its commands again, from rest");
        }
      });
  imu_sub_ =
      context.create_subscription(kImu, [this](std::shared_ptr<const sensor_msgs::msg::Imu> m) {
        const Twist2D wheels = last_wheel_twist_;
        const bool still = std::fabs(wheels.vx) < 1e-3 && std::fabs(wheels.vy) < 1e-3 &&
                           std::fabs(wheels.wz) < 1e-3 &&
                           std::fabs(limiter_.current().vx) + std::fabs(limiter_.current().vy) +
                                   std::fabs(limiter_.current().wz) ==
                               0;
        fusion_.gyro(m->angular_velocity().z(), still, now_s());
      });
  context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { cycle(); });
}

void LocomotionComponent::on_start() {
  auto flag = std::make_unique<std_msgs::msg::Bool>();
  flag->data(false);
  stalled_pub_->publish(std::move(flag));
  auto source = std::make_unique<std_msgs::msg::String>();
  source->data(active_source_);
  active_->publish(std::move(source));
  last_cycle_s_ = now_s();
}

void LocomotionComponent::command(const std::string& source,
                                  const geometry_msgs::msg::TwistStamped& m,
                                  const std::string& topic) {
  const Twist2D c{m.twist().linear().x(), m.twist().linear().y(), m.twist().angular().z()};
  // The command counts from when it arrived at the monitor. A stamp ahead of this clock (another
  // host's) counts from when that stamp was first received here, so that the monitor's re-checks,
  // which repeat the stamp, never make it live longer than its source's timeout.
  const double stamp = seconds(m.header().stamp());
  FirstSeen& seen = first_seen_[source];
  if (stamp != seen.stamp) seen = {stamp, now_s()};
  const double arrival = std::min(stamp, seen.received);
  if (mux_.submit(source, c, arrival) == CommandMux::Result::kNotFinite) {
    log().warn(topic + ": a command with NaN or Inf rejected");
    context().diagnostics().set_value("rejected_commands", static_cast<double>(mux_.rejected()));
  }
}

void LocomotionComponent::set_stalled(bool stalled, const std::string& why) {
  if (stalled == stalled_) return;
  stalled_ = stalled;
  if (stalled) {
    log().error("stall: " + why + "; the base stops until the command returns to zero");
    context().diagnostics().set_status(Diagnostics::Level::kError, "stalled: " + why);
  } else {
    log().info("stall cleared");
    if (hold_reported_.empty()) context().diagnostics().set_status(Diagnostics::Level::kOk, "ok");
  }
  auto flag = std::make_unique<std_msgs::msg::Bool>();
  flag->data(stalled);
  stalled_pub_->publish(std::move(flag));
}

std::string LocomotionComponent::wheels_hold() const {
  if (dcm_wheels_driven_ && !*dcm_wheels_driven_) {
    return "the DCM does not drive every wheel (torque off, or a wheel missing or in fault)";
  }
  return "";
}

void LocomotionComponent::cycle() {
  const double now = now_s();
  const double dt = std::clamp(now - last_cycle_s_, 0.0, 0.1);
  last_cycle_s_ = now;
  const auto active = mux_.active(now);
  const std::string source = estop_ ? "estop" : active ? active->source : "none";
  if (source != active_source_) {
    active_source_ = source;
    auto m = std::make_unique<std_msgs::msg::String>();
    m->data(source);
    active_->publish(std::move(m));
  }
  Twist2D target = active ? active->command : Twist2D{};
  const bool idle = target.vx == 0 && target.vy == 0 && target.wz == 0;
  if (!idle) idle_since_s_ = now;
  if (stalled_) {
    if (now - idle_since_s_ > 0.5) set_stalled(false, "");
    target = {};
  }
  const std::string hold = wheels_hold();
  if (hold != hold_reported_) {
    if (hold.empty()) {
      log().info(driven_once_ ? "all four wheels are driven again"
                              : "all four wheels are driven: the base is ready");
      if (!stalled_) context().diagnostics().set_status(Diagnostics::Level::kOk, "ok");
    } else if (driven_once_) {
      log().error(hold + ": the base stops until all four wheels are back");
      context().diagnostics().set_status(Diagnostics::Level::kError, hold);
    } else {
      log().info("the base waits: " + hold);  // start-up: torque not on yet
    }
    hold_reported_ = hold;
  }
  if (hold.empty() && dcm_wheels_driven_) driven_once_ = true;
  // Held: the DCM keeps every wheel at zero whatever is asked, so the ramp is held at rest with
  // them, and the base starts again from rest, at the acceleration limits, once all are driven.
  if (!hold.empty()) {
    limiter_.set_current({});
    target = {};
  }
  Twist2D limited;
  if (estop_) {
    // Zero whatever the mux says, at the emergency deceleration, on the one ramp: a release goes on
    // from where it is, at rest by then, at the acceleration limits.
    emergency_.set_current(limiter_.current());
    limited = emergency_.step({}, dt);
    limiter_.set_current(limited);
  } else {
    limited = limiter_.step(target, dt);
  }
  WheelSpeeds wheels = inverse_kinematics(geometry_, limited);
  if (saturate(wheels, max_wheel_speed_) < 1.0)
    limiter_.set_current(forward_kinematics(geometry_, wheels));
  commanded_ = wheels;
  auto c = std::make_unique<mavi_msgs::msg::JointCommand>();
  c->mode(mavi_msgs::msg::JointCommand_Constants::MODE_VELOCITY);
  c->name(
      {wheel_base_.joints[0], wheel_base_.joints[1], wheel_base_.joints[2], wheel_base_.joints[3]});
  c->velocity({wheels[0], wheels[1], wheels[2], wheels[3]});
  wheel_commands_->publish(std::move(c));

  const Time stamp_now = context().now();
  const Pose2D& p = odometry_.pose();
  auto odom = std::make_unique<nav_msgs::msg::Odometry>();
  stamp(odom->header(), stamp_now, "odom");
  odom->child_frame_id("base_link");
  odom->pose().pose().position().x(p.x);
  odom->pose().pose().position().y(p.y);
  odom->pose().pose().orientation().w(std::cos(p.yaw / 2));
  odom->pose().pose().orientation().z(std::sin(p.yaw / 2));
  const auto& cov = odometry_.covariance();
  auto& pc = odom->pose().covariance();
  pc[0] = cov[0], pc[1] = cov[1], pc[5] = cov[2], pc[6] = cov[3], pc[7] = cov[4], pc[11] = cov[5];
  pc[30] = cov[6], pc[31] = cov[7], pc[35] = cov[8];
  pc[14] = pc[21] = pc[28] = 1e6;  // z, roll, pitch: not estimated
  odom->twist().twist().linear().x(last_wheel_twist_.vx);
  odom->twist().twist().linear().y(last_wheel_twist_.vy);
  odom->twist().twist().angular().z(use_imu_ ? fusion_.rate(last_wheel_twist_.wz, now)
                                             : last_wheel_twist_.wz);
  odom_->publish(std::move(odom));
  auto tf = std::make_unique<tf2_msgs::msg::TFMessage>();
  geometry_msgs::msg::TransformStamped t;
  stamp(t.header(), stamp_now, "odom");
  t.child_frame_id("base_link");
  t.transform().translation().x(p.x);
  t.transform().translation().y(p.y);
  t.transform().rotation().w(std::cos(p.yaw / 2));
  t.transform().rotation().z(std::sin(p.yaw / 2));
  tf->transforms().push_back(t);
  tf_->publish(std::move(tf));
  if (++cycles_ % 10 != 0) return;  // the report is read once a second: 10 Hz is plenty
  Diagnostics& d = context().diagnostics();
  d.set_value("active_source", active_source_);
  d.set_value("distance_m", odometry_.distance());
  d.set_value("wheels_only_x", wheels_only_.pose().x);
  d.set_value("wheels_only_y", wheels_only_.pose().y);
  d.set_value("wheels_only_yaw", wheels_only_.pose().yaw);
  d.set_value("gyro_bias", fusion_.bias());
  d.set_value("partial_joint_states", static_cast<double>(partial_joint_states_));
}

void LocomotionComponent::on_joint_states(const sensor_msgs::msg::JointState& m) {
  std::array<std::optional<std::pair<double, double>>, 4> wheel;  // velocity, current
  for (std::size_t i = 0; i < m.name().size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      if (m.name()[i] == wheel_base_.joints[static_cast<std::size_t>(k)] &&
          i < m.velocity().size() && i < m.effort().size()) {
        wheel[static_cast<std::size_t>(k)] = std::pair{m.velocity()[i], m.effort()[i]};
      }
    }
  }
  const double stamp_s = seconds(m.header().stamp());
  const double dt =
      last_joint_stamp_s_ ? std::clamp(stamp_s - *last_joint_stamp_s_, 0.0, 0.1) : 0.0;
  last_joint_stamp_s_ = stamp_s;
  int present = 0, absent = -1;
  for (int k = 0; k < 4; ++k) {
    if (wheel[static_cast<std::size_t>(k)]) {
      ++present;
    } else {
      absent = k;
    }
  }
  const auto speed = [&](int k) {
    return wheel[static_cast<std::size_t>(k)] ? wheel[static_cast<std::size_t>(k)]->first : 0.0;
  };
  const WheelSpeeds measured{speed(0), speed(1), speed(2), speed(3)};
  if (present == 4) {
    last_wheel_twist_ = forward_kinematics(geometry_, measured);
  } else if (present == 3) {
    // A wheel's reply was lost (the DCM leaves it out): the other three fix the twist. Counted.
    last_wheel_twist_ = forward_kinematics(geometry_, complete_from_three(measured, absent));
    ++partial_joint_states_;
  } else {
    // Two or more lost: carry the last twist over the gap rather than lose the distance (a wheel
    // the DCM loses for good holds the base, through dcm/wheels_driven). Counted.
    ++partial_joint_states_;
  }
  Twist2D fused = last_wheel_twist_;
  if (use_imu_) fused.wz = fusion_.rate(last_wheel_twist_.wz, now_s());
  odometry_.update(fused, dt);
  wheels_only_.update(last_wheel_twist_, dt);
  // Stall or collision: a wheel asked to turn draws near its stall current for longer than any
  // acceleration lasts. Its encoder cannot tell (against a wall, Mecanum rollers spin in place),
  // its current can.
  for (int k = 0; k < 4; ++k) {
    const auto& w = wheel[static_cast<std::size_t>(k)];
    if (!w) continue;
    const bool stuck = std::fabs(w->second) > stall_current_a_ &&
                       std::fabs(commanded_[static_cast<std::size_t>(k)]) > 0.1;
    stall_s_[static_cast<std::size_t>(k)] =
        stuck ? stall_s_[static_cast<std::size_t>(k)] + dt : 0.0;
    if (stall_s_[static_cast<std::size_t>(k)] > stall_time_s_) {
      set_stalled(true, wheel_base_.joints[static_cast<std::size_t>(k)] + " draws " +
                            std::to_string(w->second) + " A without turning");
    }
  }
}

static const RegisterComponent<LocomotionComponent> kRegistration{"mavi::Locomotion"};

}  // namespace mavi::locomotion
