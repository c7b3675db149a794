// mavi::CollisionMonitor — the last check on every base command, whatever its source, against the
// newest scan and ultrasonic ranges (library: collision_monitor.hpp, obstacle_sensors.hpp). As
// Nav2's nav2_collision_monitor, a node of its own between the command sources and the base
// controller.
//
// Topology (the list of sources: params/command_sources.yaml, parameter sources_file, the one
// table this component and mavi::Locomotion both read):
//
//   teleop, tools ── cmd_vel (Twist), cmd_vel_stamped (TwistStamped) ──┐  (the default source)
//   navigator     ── cmd_vel/navigation (Twist)                        ─┤
//   any source    ── cmd_vel/<source> (Twist)                          ─┤
//                                                                       ▼
//                        mavi::CollisionMonitor ── cmd_vel_checked/<source> (TwistStamped)
//                                                                       ▼
//                        mavi::Locomotion (its mux: priority, timeout) ── joint_commands ─▶ DCM
//
// `input_topic` (cmd_vel) names the inputs: <input_topic>, <input_topic>_stamped and
// <input_topic>/<source>; `output_topic` (cmd_vel_checked) the outputs, <output_topic>/<source>.
// Locomotion listens to nothing else, so a launch without the monitor cannot drive the base
// unchecked: the base stands still.
//
// Each command is checked when it arrives, and the newest command of each source is checked again
// at rate_hz against the newest obstacles for as long as its source's timeout lasts. Each checked
// command goes out stamped with the time it ARRIVED here (for cmd_vel_stamped too: a command older
// than stamped_max_age_s is dropped, as a NaN or Inf one is, and counted), so that publishing it
// again never makes it live longer: locomotion's mux times each source from that stamp.
//
// Subscribes the inputs above; scan (sensor_msgs/LaserScan); tf_static (the laser's mount: the
// transform from base_link to the scan's own frame_id, composed through whatever fixed frames lie
// between; refused, and said so once, when the laser is not level: see laser_mount.hpp);
// range/<frame> for each ultrasonic_<n> frame of the robot description. The footprint is the
// description's too (`urdf_file`). Publishes the outputs above and collision_monitor/state
// (std_msgs/String, latched): `free`, or why the command of the active source (the one
// locomotion's mux picks) slows or stops; on a change of action, and once a second while it lasts.
// Until the first scan only the ultrasonic sensors count; a lidar that then places no scan for
// scan_timeout_s, silent or speaking in a frame with no usable mount, stops every moving command.
#include <cmath>
#include <cstdio>
#include <map>

#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/collision_monitor/collision_monitor.hpp"
#include "mavi/collision_monitor/laser_mount.hpp"
#include "mavi/collision_monitor/obstacle_sensors.hpp"
#include "mavi/geometry/time_conversions.hpp"
#include "mavi/locomotion/command_mux.hpp"
#include "mavi/locomotion/command_sources.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "sensor_msgs/msg/Range.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::collision_monitor {
namespace {

std::string fixed(double v, int precision) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", precision, v);
  return text;
}

// Its topics, declared once: they create the endpoints and describe() lists them. The inputs and
// outputs are named by input_topic and output_topic.
const auto kInput = subscribes<geometry_msgs::msg::Twist>(
    "<input_topic>", Qos::reliable(10), "any", "the default source (cmd_vel by default)");
const auto kInputStamped = subscribes<geometry_msgs::msg::TwistStamped>(
    "<input_topic>_stamped", Qos::reliable(10), "any",
    "the default source; dropped when older than stamped_max_age_s");
const auto kSourceInput = subscribes<geometry_msgs::msg::Twist>(
    "<input_topic>/<source>", Qos::reliable(10), "any", "per source of sources_file");
const auto kScan =
    subscribes<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data(), "10 Hz", "obstacles");
const auto kTfStatic = subscribes<tf2_msgs::msg::TFMessage>(
    "tf_static", Qos::latched(10), "latched", "base_link -> the scan's frame");
const auto kRange = subscribes<sensor_msgs::msg::Range>(
    "range/ultrasonic_<n>", Qos::sensor_data(), "25 Hz each",
    "obstacles, for each ultrasonic_<n> of the robot description");
const auto kOutput = publishes<geometry_msgs::msg::TwistStamped>(
    "<output_topic>/<source>", Qos::reliable(10), "each command, and rate_hz while it lives",
    "per source, checked; stamped at its arrival");
const auto kState = publishes<std_msgs::msg::String>(
    "collision_monitor/state", Qos::latched(1), "on change; 1 Hz while slowing or stopping",
    "latched: free, or why the active source's command slows or stops");

}  // namespace

class CollisionMonitorComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit CollisionMonitorComponent(ComponentContext& context);
  void on_start() override;

 private:
  // One source: its newest command, when it arrived, and where its checked commands go.
  struct Input {
    locomotion::CommandSource source;
    std::optional<Twist2D> command;
    Time arrival{};
    double arrival_s = 0;
    MonitorResult result;  // of the last check
    std::shared_ptr<Publisher<geometry_msgs::msg::TwistStamped>> out;
  };

  void arrived(Input& input, const geometry_msgs::msg::Twist& t, const std::string& topic);
  void check_and_publish(Input& input, double now);
  void tick();
  void report(const MonitorResult& r, double now);
  // Where the scans of `frame` are placed in base_link, from tf_static (looked up once per frame
  // until tf_static changes).
  struct Placement {
    std::optional<PlanarLaserMount> mount;
    std::string why;       // when none: what is missing, for the stop's reason
    bool refused = false;  // a mount is known but the laser is not level (logged once)
  };
  const Placement& placement(const std::string& frame);
  void on_scan(const sensor_msgs::msg::LaserScan& m);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  const std::string urdf_file_;
  const robot::RobotDescription description_;
  const locomotion::CommandSources sources_;
  CollisionMonitorParams params_;
  ObstacleSensors sensors_;
  locomotion::CommandMux mux_;  // the same choice as locomotion's: whose result is the state
  std::vector<Input> inputs_;   // as sources_.sources
  double stamped_max_age_s_;
  robot::TransformTree static_frames_;           // tf_static as received
  std::map<std::string, Placement> placements_;  // by scan frame; cleared by tf_static
  std::map<std::string, std::string> told_;      // by scan frame: what the log last said of it
  MonitorResult::Action action_ = MonitorResult::Action::kFree;
  double published_s_ = -1e9, warned_s_ = -1e9;
  std::uint64_t stops_ = 0, rejected_ = 0, rejected_stale_ = 0, unplaced_scans_ = 0;

  std::shared_ptr<Publisher<std_msgs::msg::String>> state_;
  std::vector<std::shared_ptr<Subscription<geometry_msgs::msg::Twist>>> twist_subs_;
  std::shared_ptr<Subscription<geometry_msgs::msg::TwistStamped>> stamped_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::LaserScan>> scan_sub_;
  std::shared_ptr<Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_;
  std::vector<std::shared_ptr<Subscription<sensor_msgs::msg::Range>>> range_subs_;
};

ComponentDescription CollisionMonitorComponent::describe() {
  ComponentDescription d;
  d.summary =
      "the last check on every base command (scan, ultrasonics, footprint): cmd_vel -> "
      "cmd_vel_checked/<source>";
  d.parameters
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the footprint and the ultrasonic mounts"})
      .declare("sources_file", "command_sources.yaml",
               {.description = "the command sources (shared with mavi::Locomotion)"})
      .declare("input_topic", "cmd_vel",
               {.description = "inputs: <it> and <it>_stamped (the default source), "
                               "<it>/<source>"})
      .declare("output_topic", "cmd_vel_checked",
               {.description = "outputs: <it>/<source>, TwistStamped at the command's arrival"})
      .declare("rate_hz", 100.0,
               {.unit = "Hz",
                .description = "each live command is checked again this often",
                .min = 10,
                .max = 1000})
      .declare("stamped_max_age_s", 0.5,
               {.unit = "s",
                .description = "older <input_topic>_stamped commands are dropped",
                .min = 0.01,
                .max = 10})
      .declare("stop_margin", 0.05,
               {.unit = "m", .description = "around the footprint: contact", .min = 0, .max = 1})
      .declare("slow_margin", 0.15,
               {.unit = "m",
                .description = "around the footprint: slow to slow_factor (0.30 slowed the base in "
                               "the whole of the flat's corridor)",
                .min = 0,
                .max = 3})
      .declare("slow_factor", 0.4,
               {.description = "speed share near obstacles", .min = 0.01, .max = 1})
      .declare("horizon_s", 0.5,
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
  d.topics = {kInput.describe(),  kInputStamped.describe(), kSourceInput.describe(),
              kScan.describe(),   kTfStatic.describe(),     kRange.describe(),
              kOutput.describe(), kState.describe()};
  return d;
}

CollisionMonitorComponent::CollisionMonitorComponent(ComponentContext& context)
    : Component(context),
      urdf_file_(find_params_file(params().get<std::string>("urdf_file"), "urdf_file")),
      description_(robot::RobotDescription::load(urdf_file_)),
      sources_(locomotion::load_command_sources(
          find_params_file(params().get<std::string>("sources_file"), "sources_file"))),
      params_([&] {
        CollisionMonitorParams m = footprint_params(description_.footprint(), urdf_file_);
        m.stop_margin = params().get<double>("stop_margin");
        m.slow_margin = params().get<double>("slow_margin");
        m.slow_factor = params().get<double>("slow_factor");
        m.horizon_s = params().get<double>("horizon_s");
        m.validate();
        return m;
      }()),
      sensors_(
          [&] {
            ObstacleSensorParams o;
            o.scan_timeout_s = params().get<double>("scan_timeout_s");
            return o;
          }(),
          params_, description_.numbered_mounts("ultrasonic_")),
      mux_(sources_.sources),
      stamped_max_age_s_(params().get<double>("stamped_max_age_s")) {
  const std::string in = params().get<std::string>("input_topic");
  const std::string out = params().get<std::string>("output_topic");
  if (in == out)
    throw std::invalid_argument("input_topic and output_topic are both '" + in +
                                "': the monitor would check its own output");
  for (const auto& s : sources_.sources) {
    Input input;
    input.source = s;
    input.out = context.create_publisher(kOutput, {out, s.name});
    inputs_.push_back(std::move(input));
  }
  state_ = context.create_publisher(kState);
  // inputs_ is complete: the callbacks below may keep references into it.
  Input* default_input = nullptr;
  for (Input& input : inputs_) {
    if (input.source.name == sources_.default_source) default_input = &input;
    const std::string topic = in + "/" + input.source.name;
    twist_subs_.push_back(context.create_subscription(
        kSourceInput,
        [this, &input, topic](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          arrived(input, *m, topic);
        },
        {in, input.source.name}));
  }
  twist_subs_.push_back(context.create_subscription(
      kInput,
      [this, default_input, in](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
        arrived(*default_input, *m, in);
      },
      in));
  stamped_sub_ = context.create_subscription(
      kInputStamped,
      [this, default_input, in](std::shared_ptr<const geometry_msgs::msg::TwistStamped> m) {
        const double age = now_s() - seconds(m->header().stamp());
        if (!(age <= stamped_max_age_s_)) {
          ++rejected_stale_;
          this->context().diagnostics().set_value("stale_stamped_commands",
                                                  static_cast<double>(rejected_stale_));
          log().warn(in + "_stamped rejected: " + std::to_string(age) + " s old (max " +
                     std::to_string(stamped_max_age_s_) + ")");
          return;
        }
        arrived(*default_input, m->twist(), in + "_stamped");
      },
      in);
  tf_static_sub_ = context.create_subscription(
      kTfStatic, [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
        robot::add_transforms(static_frames_, *m);
        placements_.clear();  // looked up again at the next scan: a mount may have changed
      });
  scan_sub_ = context.create_subscription(
      kScan, [this](std::shared_ptr<const sensor_msgs::msg::LaserScan> m) { on_scan(*m); });
  // The mounts are the description's ultrasonic_0, ultrasonic_1, ... in order: mounts[n] is
  // ultrasonic_<n>, on range/ultrasonic_<n>.
  const auto& mounts = sensors_.ultrasonic_mounts();
  for (std::size_t n = 0; n < mounts.size(); ++n) {
    range_subs_.push_back(context.create_subscription(
        kRange,
        [this, n](std::shared_ptr<const sensor_msgs::msg::Range> m) {
          sensors_.add_range(now_s(), n, m->range(), m->field_of_view(), m->min_range());
        },
        std::to_string(n)));
  }
  context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { tick(); });
  std::string names;
  for (const auto& s : sources_.sources) names += (names.empty() ? "" : ", ") + s.name;
  log().info(str("checking ", in, " (", sources_.default_source, "), ", in, "/{", names, "} -> ",
                 out, "/<source>; footprint ", fixed(2 * params_.half_length, 2), " x ",
                 fixed(2 * params_.half_width, 2), " m and ", mounts.size(), " ultrasonic sensor",
                 mounts.size() == 1 ? "" : "s", " from ", urdf_file_));
}

void CollisionMonitorComponent::on_start() {
  auto m = std::make_unique<std_msgs::msg::String>();
  m->data("free");
  state_->publish(std::move(m));
  context().diagnostics().set_value("stops", 0.0);
}

const CollisionMonitorComponent::Placement& CollisionMonitorComponent::placement(
    const std::string& frame) {
  if (const auto known = placements_.find(frame); known != placements_.end()) return known->second;
  Placement p;
  std::string told;
  if (const auto t = static_frames_.lookup("base_link", frame)) {
    p.mount = planar_laser_mount(*t);
    if (p.mount) {
      told = str("laser '", frame, "' at ", fixed(p.mount->x, 3), ", ", fixed(p.mount->y, 3),
                 " m, ", fixed(p.mount->yaw, 3), " rad in base_link");
    } else {
      p.refused = true;
      p.why = "its mount leans " + fixed(laser_tilt(*t), 3) +
              " rad from base_link's z axis, at most " + fixed(kMaxLaserTilt, 4) +
              ": tilted or upside down";
      told = "laser '" + frame + "' refused: " + p.why +
             ", its scan would be off the base's plane or mirrored in it; scans in '" + frame +
             "' are not used and leave the base blind";
    }
  } else {
    p.why = "no base_link -> " + frame + " on tf_static";
  }
  // Said once, and again only when it changes (tf_static is latched and may come again).
  if (!told.empty() && told_[frame] != told) {
    told_[frame] = told;
    if (p.mount)
      log().info(told);
    else
      log().error(told);
  }
  return placements_.emplace(frame, std::move(p)).first->second;
}

void CollisionMonitorComponent::on_scan(const sensor_msgs::msg::LaserScan& m) {
  const std::string& frame = m.header().frame_id();
  const Placement& p = placement(frame);
  if (!p.mount) {
    // Heard but not placed: it sees nothing, and counts as silent once the scan timeout passes.
    sensors_.add_unplaced_scan(now_s(), frame, p.why);
    if (!p.refused && unplaced_scans_++ % 50 == 0)
      log().warn("scan in frame '" + frame + "' skipped: " + p.why);
    return;
  }
  sensors_.add_scan(now_s(), m.ranges(), m.angle_min(), m.angle_increment(), m.range_min(),
                    m.range_max(), p.mount->x, p.mount->y, p.mount->yaw);
}

void CollisionMonitorComponent::arrived(Input& input, const geometry_msgs::msg::Twist& t,
                                        const std::string& topic) {
  const Twist2D c{t.linear().x(), t.linear().y(), t.angular().z()};
  if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.wz)) {
    // Never passed on: the source's last good command, if any, lives out its own timeout.
    ++rejected_;
    log().warn(topic + ": a command with NaN or Inf rejected");
    context().diagnostics().set_value("rejected_commands", static_cast<double>(rejected_));
    return;
  }
  input.command = c;
  input.arrival = context().now();
  input.arrival_s = to_seconds(input.arrival.time_since_epoch());
  mux_.submit(input.source.name, c, input.arrival_s);
  check_and_publish(input, input.arrival_s);
}

void CollisionMonitorComponent::check_and_publish(Input& input, double now) {
  input.result = check_command(params_, sensors_, *input.command, now);
  auto m = std::make_unique<geometry_msgs::msg::TwistStamped>();
  stamp(m->header(), input.arrival, "base_link");
  const Twist2D& c = input.result.command;  // zero when stopped
  m->twist().linear().x(c.vx);
  m->twist().linear().y(c.vy);
  m->twist().angular().z(c.wz);
  input.out->publish(std::move(m));
}

void CollisionMonitorComponent::tick() {
  const double now = now_s();
  // The same rule as locomotion's mux: a command counts while now - arrival <= its timeout.
  for (Input& input : inputs_)
    if (input.command && now - input.arrival_s <= input.source.timeout_s)
      check_and_publish(input, now);
  const auto active = mux_.active(now);
  MonitorResult idle;  // no live command: nothing moves, nothing to report
  const Input* shown = nullptr;
  for (const Input& input : inputs_)
    if (active && input.source.name == active->source) shown = &input;
  report(shown ? shown->result : idle, now);
}

void CollisionMonitorComponent::report(const MonitorResult& r, double now) {
  // Reported on a change of action, and while it lasts once a second (the reason changes with
  // every cycle's distance).
  if (r.action == action_ && (r.action == MonitorResult::Action::kFree || now - published_s_ < 1.0))
    return;
  if (r.action == MonitorResult::Action::kStop && action_ != r.action) {
    ++stops_;
    context().diagnostics().set_value("stops", static_cast<double>(stops_));
    // Against a wall the sensors' noise flips stop and slow every few cycles: one line in 2 s.
    if (now - warned_s_ >= 2.0) {
      log().warn("collision monitor: " + r.reason);
      warned_s_ = now;
    }
  }
  action_ = r.action;
  published_s_ = now;
  auto m = std::make_unique<std_msgs::msg::String>();
  m->data(r.action == MonitorResult::Action::kFree ? "free" : r.reason);
  state_->publish(std::move(m));
}

static const RegisterComponent<CollisionMonitorComponent> kRegistration{"mavi::CollisionMonitor"};

}  // namespace mavi::collision_monitor
