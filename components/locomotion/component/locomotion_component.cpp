// mavi::Locomotion — the holonomic base controller (library: mecanum_kinematics.hpp, odometry.hpp,
// command_mux.hpp, velocity_limiter.hpp, yaw_fusion.hpp).
//
// Subscribes cmd_vel (geometry_msgs/Twist) and cmd_vel_stamped (TwistStamped, dropped when older
// than stamped_max_age_s) as the source `default_source`, and cmd_vel/<source> for every named
// source; joint_states (the wheels) and imu/body.
// Publishes joint_commands (the wheels' velocity goals, by joint name, to the DCM), odom
// (nav_msgs/Odometry odom -> base_link) and tf at rate_hz, locomotion/active_source and
// locomotion/stalled (latched, on change), and dcm/torque (on at start, if enable_torque).
//
// The collision monitor (mavi/planner/collision_monitor.hpp) checks the active command, whatever
// its source, against the newest scan (laser mount from tf_static) and ultrasonic ranges
// (range/ultrasonic_<n>), slowing or stopping it; its state goes to collision_monitor/state
// (latched, on change). Until the first scan it only has the ultrasonic sensors; a lidar that
// then falls silent stops the base.
//
// Every cycle: the mux picks the active command; none (its source timed out: the link dropped),
// a stall, or a wheel that is not driven (its state has not come for wheel_state_timeout_s, or
// dcm/wheels_driven says false: the other three would drive the base where nobody asked, and the
// DCM holds them still) means a target of zero, which the limiter reaches at the deceleration
// limits; the wheel speeds follow from the inverse kinematics, all scaled together if one would
// exceed the wheels' limit. Odometry integrates the measured wheel
// speeds (forward kinematics) with the yaw rate fused from the body IMU, on every joint_states
// message; a wheel left out of one is completed from the other three (complete_from_three).
#include <cmath>
#include <limits>

#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/locomotion/command_mux.hpp"
#include "mavi/locomotion/mecanum_kinematics.hpp"
#include "mavi/locomotion/odometry.hpp"
#include "mavi/locomotion/velocity_limiter.hpp"
#include "mavi/locomotion/yaw_fusion.hpp"
#include "mavi/planner/collision_monitor.hpp"
#include "mavi/planner/obstacle_sensors.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "sensor_msgs/msg/Imu.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "sensor_msgs/msg/Range.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::locomotion {
namespace {

constexpr const char* kWheels[4] = {"front_left_wheel", "front_right_wheel", "rear_left_wheel",
                                    "rear_right_wheel"};

double seconds(const builtin_interfaces::msg::Time& t) { return t.sec() + t.nanosec() * 1e-9; }

std::vector<CommandSource> sources_from(const Parameters& p) {
  const auto names = p.get<std::vector<std::string>>("sources");
  const auto priorities = p.get<std::vector<std::int64_t>>("source_priorities");
  const auto timeouts = p.get<std::vector<double>>("source_timeouts_s");
  if (names.size() != priorities.size() || names.size() != timeouts.size()) {
    throw std::invalid_argument(
        "sources, source_priorities and source_timeouts_s need one entry per source (got " +
        std::to_string(names.size()) + ", " + std::to_string(priorities.size()) + ", " +
        std::to_string(timeouts.size()) + ")");
  }
  std::vector<CommandSource> out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out.push_back({names[i], static_cast<int>(priorities[i]), timeouts[i]});
  return out;
}

}  // namespace

class LocomotionComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit LocomotionComponent(ComponentContext& context);
  void on_start() override;

 private:
  void command(const std::string& source, const geometry_msgs::msg::Twist& t, const char* topic);
  void cycle();
  void on_joint_states(const sensor_msgs::msg::JointState& m);
  void set_stalled(bool stalled, const std::string& why);
  // The first wheel whose state is older than wheel_state_timeout_s, once any has come.
  std::optional<int> missing_wheel(double now) const;
  // Why the wheels hold the base still (empty: they do not).
  std::string wheels_hold(double now) const;
  Twist2D monitored(const Twist2D& target, double now);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  MecanumGeometry geometry_;
  double max_wheel_speed_ = 5.0;
  CommandMux mux_;
  VelocityLimiter limiter_;
  Odometry odometry_;
  Odometry wheels_only_;  // the same without the IMU, for comparison (diagnostics)
  YawRateFusion fusion_;
  bool use_imu_;
  std::string default_source_;
  double stamped_max_age_s_;
  double stall_current_a_, stall_time_s_;
  WheelSpeeds commanded_{};
  std::array<double, 4> stall_s_{};
  bool stalled_ = false;
  double wheel_state_timeout_s_;
  std::array<double, 4> wheel_seen_s_{};  // when each wheel's state last came
  bool wheels_reported_ = false;  // any has come (before the DCM is up, nothing to wait for)
  std::optional<bool> dcm_wheels_driven_;  // dcm/wheels_driven; none: no DCM says
  std::string hold_reported_;
  bool driven_once_ = false;  // the wheels have been driven: a hold from now on is a loss
  double idle_since_s_ = 0;
  std::string active_source_ = "none";
  std::optional<double> last_joint_stamp_s_;
  Twist2D last_wheel_twist_;
  std::uint64_t partial_joint_states_ = 0, rejected_stale_ = 0;
  double last_cycle_s_ = 0;
  std::uint64_t cycles_ = 0;
  bool monitor_enabled_;
  planner::CollisionMonitorParams monitor_params_;
  planner::ObstacleSensors sensors_;
  std::optional<std::array<double, 3>> laser_mount_;
  std::string laser_frame_;
  planner::MonitorResult::Action monitor_action_ = planner::MonitorResult::Action::kFree;
  double monitor_published_s_ = -1e9, monitor_warned_s_ = -1e9;
  std::uint64_t monitor_stops_ = 0;

  std::shared_ptr<Publisher<mavi_msgs::msg::JointCommand>> wheel_commands_;
  std::shared_ptr<Publisher<nav_msgs::msg::Odometry>> odom_;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_;
  std::shared_ptr<Publisher<std_msgs::msg::String>> active_;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> stalled_pub_;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> torque_;
  std::vector<std::shared_ptr<Subscription<geometry_msgs::msg::Twist>>> twist_subs_;
  std::shared_ptr<Subscription<geometry_msgs::msg::TwistStamped>> stamped_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> joints_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> wheels_driven_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::Imu>> imu_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::LaserScan>> scan_sub_;
  std::shared_ptr<Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_;
  std::vector<std::shared_ptr<Subscription<sensor_msgs::msg::Range>>> range_subs_;
  std::shared_ptr<Publisher<std_msgs::msg::String>> monitor_pub_;
};

ComponentDescription LocomotionComponent::describe() {
  ComponentDescription d;
  d.summary =
      "holonomic base: command mux, limits, watchdog, Mecanum kinematics, odometry fused with the "
      "IMU";
  d.parameters
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: base geometry and the wheels' limits"})
      .declare("rate_hz", 100.0,
               {.unit = "Hz", .description = "control and odometry rate", .min = 10, .max = 1000})
      .declare("sources", std::vector<std::string>{"safety", "teleop", "navigation"},
               {.description = "command sources, on cmd_vel/<name>"})
      .declare("source_priorities", std::vector<std::int64_t>{100, 50, 10},
               {.description = "higher wins", .min = 0, .max = 1000})
      .declare("source_timeouts_s", std::vector<double>{0.2, 0.2, 0.5},
               {.unit = "s",
                .description = "a source's command counts this long",
                .min = 0.01,
                .max = 10})
      .declare("default_source", "teleop",
               {.description = "the source cmd_vel and cmd_vel_stamped feed"})
      .declare("stamped_max_age_s", 0.5,
               {.unit = "s",
                .description = "older TwistStamped commands are dropped",
                .min = 0.01,
                .max = 10})
      .declare("max_velocity", std::vector<double>{0.5, 0.4, 1.5},
               {.unit = "m/s, m/s, rad/s", .description = "x, y, yaw", .min = 0, .max = 5})
      .declare("max_acceleration", std::vector<double>{0.6, 0.6, 2.0},
               {.unit = "per s", .description = "x, y, yaw", .min = 0.01, .max = 20})
      .declare("max_deceleration", std::vector<double>{1.2, 1.2, 3.0},
               {.unit = "per s", .description = "x, y, yaw", .min = 0.01, .max = 40})
      .declare("use_imu", true, {.description = "fuse the body IMU's yaw rate into the odometry"})
      .declare("stall_current_a", 3.5,
               {.unit = "A",
                .description = "a wheel drawing this much without turning is stalled",
                .min = 0.1,
                .max = 10})
      .declare("stall_time_s", 0.3,
               {.unit = "s", .description = "for this long", .min = 0.02, .max = 5})
      .declare("wheel_state_timeout_s", 0.1,
               {.unit = "s",
                .description = "a wheel whose state has not come this long (the DCM lost it) stops "
                               "the base until it is back",
                .min = 0.02,
                .max = 2})
      .declare("enable_torque", true, {.description = "ask the DCM for torque at start"})
      .declare("collision_monitor", true,
               {.description = "slow and stop commands that would reach an obstacle"})
      .declare("footprint", std::vector<double>{0.66, 0.60},
               {.unit = "m",
                .description = "length, width of the base about base_link (the simulated body's)",
                .min = 0.05,
                .max = 3})
      .declare("monitor_stop_margin", 0.05,
               {.unit = "m", .description = "around the footprint: contact", .min = 0, .max = 1})
      .declare("monitor_slow_margin", 0.15,
               {.unit = "m",
                .description = "around the footprint: slow to monitor_slow_factor (0.30 slowed the "
                               "base in the whole of the flat's corridor)",
                .min = 0,
                .max = 3})
      .declare("monitor_slow_factor", 0.4,
               {.description = "speed share near obstacles", .min = 0.01, .max = 1})
      .declare("monitor_horizon_s", 0.5,
               {.unit = "s",
                .description = "time to contact kept when approaching (about the time to stop: 0.5 "
                               "m/s at 1.2 m/s^2)",
                .min = 0.1,
                .max = 10})
      .declare("scan_timeout_s", 0.5,
               {.unit = "s",
                .description = "a lidar silent this long stops the base",
                .min = 0.05,
                .max = 10});
  using Dir = TopicDescription::Direction;
  d.topics = {
      {Dir::kSubscribes, "cmd_vel", "geometry_msgs/msg/Twist", "any", "the default source"},
      {Dir::kSubscribes, "cmd_vel_stamped", "geometry_msgs/msg/TwistStamped", "any",
       "the default source, with an age check"},
      {Dir::kSubscribes, "cmd_vel/<source>", "geometry_msgs/msg/Twist", "any", "per named source"},
      {Dir::kSubscribes, "joint_states", "sensor_msgs/msg/JointState", "100 Hz", "the wheels"},
      {Dir::kSubscribes, "dcm/wheels_driven", "std_msgs/msg/Bool", "latched",
       "false holds the base still"},
      {Dir::kSubscribes, "imu/body", "sensor_msgs/msg/Imu", "100 Hz", "yaw rate"},
      {Dir::kSubscribes, "scan", "sensor_msgs/msg/LaserScan", "10 Hz", "the collision monitor"},
      {Dir::kSubscribes, "tf_static", "tf2_msgs/msg/TFMessage", "latched",
       "base_link -> the scan's frame"},
      {Dir::kSubscribes, "range/ultrasonic_<n>", "sensor_msgs/msg/Range", "25 Hz each",
       "the collision monitor"},
      {Dir::kPublishes, "collision_monitor/state", "std_msgs/msg/String", "on change",
       "latched: free, or why it slows or stops"},
      {Dir::kPublishes, "joint_commands", "mavi_msgs/msg/JointCommand", "rate_hz",
       "wheel velocity goals"},
      {Dir::kPublishes, "odom", "nav_msgs/msg/Odometry", "rate_hz", "odom -> base_link"},
      {Dir::kPublishes, "tf", "tf2_msgs/msg/TFMessage", "rate_hz", "odom -> base_link"},
      {Dir::kPublishes, "locomotion/active_source", "std_msgs/msg/String", "on change", "latched"},
      {Dir::kPublishes, "locomotion/stalled", "std_msgs/msg/Bool", "on change",
       "latched: the base is stopped by a stall"}};
  return d;
}

LocomotionComponent::LocomotionComponent(ComponentContext& context)
    : Component(context),
      mux_(sources_from(params())),
      limiter_([&] {
        const auto v = params().get<std::vector<double>>("max_velocity");
        const auto a = params().get<std::vector<double>>("max_acceleration");
        const auto d = params().get<std::vector<double>>("max_deceleration");
        if (v.size() != 3 || a.size() != 3 || d.size() != 3)
          throw std::invalid_argument("max_velocity/acceleration/deceleration: [x, y, yaw]");
        return std::array<AxisLimits, 3>{AxisLimits{v[0], a[0], d[0]}, AxisLimits{v[1], a[1], d[1]},
                                         AxisLimits{v[2], a[2], d[2]}};
      }()),
      use_imu_(params().get<bool>("use_imu")),
      default_source_(params().get<std::string>("default_source")),
      stamped_max_age_s_(params().get<double>("stamped_max_age_s")),
      stall_current_a_(params().get<double>("stall_current_a")),
      stall_time_s_(params().get<double>("stall_time_s")),
      wheel_state_timeout_s_(params().get<double>("wheel_state_timeout_s")),
      monitor_enabled_(params().get<bool>("collision_monitor")),
      monitor_params_([&] {
        const auto f = params().get<std::vector<double>>("footprint");
        if (f.size() != 2) throw std::invalid_argument("footprint: [length, width]");
        planner::CollisionMonitorParams m;
        m.half_length = f[0] / 2, m.half_width = f[1] / 2;
        m.stop_margin = params().get<double>("monitor_stop_margin");
        m.slow_margin = params().get<double>("monitor_slow_margin");
        m.slow_factor = params().get<double>("monitor_slow_factor");
        m.horizon_s = params().get<double>("monitor_horizon_s");
        m.validate();
        return m;
      }()),
      sensors_(
          [&] {
            planner::ObstacleSensorParams o;
            o.scan_timeout_s = params().get<double>("scan_timeout_s");
            return o;
          }(),
          monitor_params_) {
  // The wheel base is the robot description's (the bus layout holds only the bus).
  const robot::WheelBase base =
      robot::RobotDescription::load(
          find_params_file(params().get<std::string>("urdf_file"), "urdf_file"))
          .wheel_base();
  geometry_ = {base.wheel_radius, base.lx, base.ly};
  if (base.max_wheel_velocity > 0)
    max_wheel_speed_ = std::min(max_wheel_speed_, base.max_wheel_velocity);
  bool known = false;
  for (const auto& s : mux_.sources()) known |= s.name == default_source_;
  if (!known)
    throw std::invalid_argument("default_source '" + default_source_ + "' is not one of sources");

  wheel_commands_ =
      context.create_publisher<mavi_msgs::msg::JointCommand>("joint_commands", Qos::reliable(10));
  odom_ = context.create_publisher<nav_msgs::msg::Odometry>("odom", Qos::reliable(10));
  tf_ = context.create_publisher<tf2_msgs::msg::TFMessage>("tf", Qos::reliable(100));
  active_ =
      context.create_publisher<std_msgs::msg::String>("locomotion/active_source", Qos::latched(1));
  stalled_pub_ =
      context.create_publisher<std_msgs::msg::Bool>("locomotion/stalled", Qos::latched(1));
  torque_ = context.create_publisher<std_msgs::msg::Bool>("dcm/torque", Qos::reliable(10));
  twist_subs_.push_back(context.create_subscription<geometry_msgs::msg::Twist>(
      "cmd_vel", Qos::reliable(10), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
        command(default_source_, *m, "cmd_vel");
      }));
  for (const auto& s : mux_.sources()) {
    const std::string name = s.name;
    twist_subs_.push_back(context.create_subscription<geometry_msgs::msg::Twist>(
        "cmd_vel/" + name, Qos::reliable(10),
        [this, name](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          command(name, *m, "cmd_vel/<source>");
        }));
  }
  stamped_sub_ = context.create_subscription<geometry_msgs::msg::TwistStamped>(
      "cmd_vel_stamped", Qos::reliable(10),
      [this](std::shared_ptr<const geometry_msgs::msg::TwistStamped> m) {
        const double age = now_s() - seconds(m->header().stamp());
        if (!(age <= stamped_max_age_s_)) {
          ++rejected_stale_;
          this->context().diagnostics().set_value("stale_stamped_commands",
                                                  static_cast<double>(rejected_stale_));
          log().warn("cmd_vel_stamped rejected: " + std::to_string(age) + " s old (max " +
                     std::to_string(stamped_max_age_s_) + ")");
          return;
        }
        command(default_source_, m->twist(), "cmd_vel_stamped");
      });
  wheels_driven_sub_ = context.create_subscription<std_msgs::msg::Bool>(
      "dcm/wheels_driven", Qos::latched(1),
      [this](std::shared_ptr<const std_msgs::msg::Bool> m) { dcm_wheels_driven_ = m->data(); });
  joints_sub_ = context.create_subscription<sensor_msgs::msg::JointState>(
      "joint_states", Qos::sensor_data(),
      [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) { on_joint_states(*m); });
  imu_sub_ = context.create_subscription<sensor_msgs::msg::Imu>(
      "imu/body", Qos::sensor_data(), [this](std::shared_ptr<const sensor_msgs::msg::Imu> m) {
        const Twist2D wheels = last_wheel_twist_;
        const bool still = std::fabs(wheels.vx) < 1e-3 && std::fabs(wheels.vy) < 1e-3 &&
                           std::fabs(wheels.wz) < 1e-3 &&
                           std::fabs(limiter_.current().vx) + std::fabs(limiter_.current().vy) +
                                   std::fabs(limiter_.current().wz) ==
                               0;
        fusion_.gyro(m->angular_velocity().z(), still, now_s());
      });
  if (monitor_enabled_) {
    monitor_pub_ =
        context.create_publisher<std_msgs::msg::String>("collision_monitor/state", Qos::latched(1));
    tf_static_sub_ = context.create_subscription<tf2_msgs::msg::TFMessage>(
        "tf_static", Qos::latched(10), [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
          for (const auto& t : m->transforms()) {
            if (t.header().frame_id() != "base_link") continue;
            const auto& q = t.transform().rotation();
            const double yaw = std::atan2(2 * (q.w() * q.z() + q.x() * q.y()),
                                          1 - 2 * (q.y() * q.y() + q.z() * q.z()));
            laser_mount_ = std::array<double, 3>{t.transform().translation().x(),
                                                 t.transform().translation().y(), yaw};
            laser_frame_ = t.child_frame_id();
          }
        });
    scan_sub_ = context.create_subscription<sensor_msgs::msg::LaserScan>(
        "scan", Qos::sensor_data(), [this](std::shared_ptr<const sensor_msgs::msg::LaserScan> m) {
          if (!laser_mount_ || m->header().frame_id() != laser_frame_)
            return;  // where it looks from is unknown
          const auto& mount = *laser_mount_;
          sensors_.add_scan(now_s(), m->ranges(), m->angle_min(), m->angle_increment(),
                            m->range_min(), m->range_max(), mount[0], mount[1], mount[2]);
        });
    for (int n = 0; n < 12; ++n) {
      range_subs_.push_back(context.create_subscription<sensor_msgs::msg::Range>(
          "range/ultrasonic_" + std::to_string(n), Qos::sensor_data(),
          [this, n](std::shared_ptr<const sensor_msgs::msg::Range> m) {
            sensors_.add_range(now_s(), n, m->range(), m->field_of_view(), m->min_range());
          }));
    }
  }
  context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { cycle(); });
}

Twist2D LocomotionComponent::monitored(const Twist2D& target, double now) {
  if (!monitor_enabled_) return target;
  planner::MonitorResult r;
  if (sensors_.lidar_lost(now) && (target.vx != 0 || target.vy != 0 || target.wz != 0)) {
    r.action = planner::MonitorResult::Action::kStop;
    r.scale = 0;
    r.reason = "stop: no scan for more than the scan timeout: the base is blind";
  } else {
    r = planner::monitor_command(monitor_params_, sensors_.points(now),
                                 {target.vx, target.vy, target.wz});
  }
  // Reported on a change of action, and while it lasts once a second (the reason changes with
  // every cycle's distance).
  if (r.action != monitor_action_ ||
      (r.action != planner::MonitorResult::Action::kFree && now - monitor_published_s_ >= 1.0)) {
    if (r.action == planner::MonitorResult::Action::kStop && monitor_action_ != r.action) {
      ++monitor_stops_;
      // Against a wall the sensors' noise flips stop and slow every few cycles: one line in 2 s.
      if (now - monitor_warned_s_ >= 2.0) {
        log().warn("collision monitor: " + r.reason);
        monitor_warned_s_ = now;
      }
    }
    monitor_action_ = r.action;
    monitor_published_s_ = now;
    auto m = std::make_unique<std_msgs::msg::String>();
    m->data(r.action == planner::MonitorResult::Action::kFree ? "free" : r.reason);
    monitor_pub_->publish(std::move(m));
  }
  return r.action == planner::MonitorResult::Action::kStop
             ? Twist2D{}
             : Twist2D{r.command.vx, r.command.vy, r.command.wz};
}

void LocomotionComponent::on_start() {
  auto flag = std::make_unique<std_msgs::msg::Bool>();
  flag->data(false);
  stalled_pub_->publish(std::move(flag));
  auto source = std::make_unique<std_msgs::msg::String>();
  source->data(active_source_);
  active_->publish(std::move(source));
  if (monitor_pub_) {
    auto m = std::make_unique<std_msgs::msg::String>();
    m->data("free");
    monitor_pub_->publish(std::move(m));
  }
  if (params().get<bool>("enable_torque")) {
    auto on = std::make_unique<std_msgs::msg::Bool>();
    on->data(true);
    torque_->publish(std::move(on));
  }
  last_cycle_s_ = now_s();
}

void LocomotionComponent::command(const std::string& source, const geometry_msgs::msg::Twist& t,
                                  const char* topic) {
  const Twist2D c{t.linear().x(), t.linear().y(), t.angular().z()};
  if (mux_.submit(source, c, now_s()) == CommandMux::Result::kNotFinite) {
    log().warn(std::string(topic) + ": a command with NaN or Inf rejected");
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

std::optional<int> LocomotionComponent::missing_wheel(double now) const {
  if (!wheels_reported_) return std::nullopt;
  for (int k = 0; k < 4; ++k) {
    if (now - wheel_seen_s_[static_cast<std::size_t>(k)] > wheel_state_timeout_s_) return k;
  }
  return std::nullopt;
}

std::string LocomotionComponent::wheels_hold(double now) const {
  if (const auto k = missing_wheel(now))
    return str(kWheels[*k], ": no state for more than ", wheel_state_timeout_s_, " s");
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
  const std::string source = active ? active->source : "none";
  if (source != active_source_) {
    active_source_ = source;
    auto m = std::make_unique<std_msgs::msg::String>();
    m->data(source);
    active_->publish(std::move(m));
  }
  Twist2D target = monitored(active ? active->command : Twist2D{}, now);
  const bool idle = target.vx == 0 && target.vy == 0 && target.wz == 0;
  if (!idle) idle_since_s_ = now;
  if (stalled_) {
    if (now - idle_since_s_ > 0.5) set_stalled(false, "");
    target = {};
  }
  const std::string hold = wheels_hold(now);
  if (!hold.empty()) target = {};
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
  if (hold.empty() && (wheels_reported_ || dcm_wheels_driven_)) driven_once_ = true;
  Twist2D limited = limiter_.step(target, dt);
  WheelSpeeds wheels = inverse_kinematics(geometry_, limited);
  if (saturate(wheels, max_wheel_speed_) < 1.0)
    limiter_.set_current(forward_kinematics(geometry_, wheels));
  commanded_ = wheels;
  auto c = std::make_unique<mavi_msgs::msg::JointCommand>();
  c->mode(mavi_msgs::msg::JointCommand_Constants::MODE_VELOCITY);
  c->name({kWheels[0], kWheels[1], kWheels[2], kWheels[3]});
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
  d.set_value("stale_stamped_commands", static_cast<double>(rejected_stale_));
  d.set_value("collision_monitor_stops", static_cast<double>(monitor_stops_));
}

void LocomotionComponent::on_joint_states(const sensor_msgs::msg::JointState& m) {
  std::array<std::optional<std::pair<double, double>>, 4> wheel;  // velocity, current
  for (std::size_t i = 0; i < m.name().size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      if (m.name()[i] == kWheels[k] && i < m.velocity().size() && i < m.effort().size()) {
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
      wheel_seen_s_[static_cast<std::size_t>(k)] = now_s();
      wheels_reported_ = true;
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
    // Two or more lost: carry the last twist over the gap rather than lose the distance (the base
    // is stopped after wheel_state_timeout_s). Counted.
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
      set_stalled(true, std::string(kWheels[k]) + " draws " + std::to_string(w->second) +
                            " A without turning");
    }
  }
}

static const RegisterComponent<LocomotionComponent> kRegistration{"mavi::Locomotion"};

}  // namespace mavi::locomotion
