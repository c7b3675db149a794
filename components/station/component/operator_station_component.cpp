// mavi::OperatorStation — the operator's station on the client host: one web page, served here,
// bridged to the robot's topics (the wire protocol: components/station/PROTOCOL.md; the libraries:
// control_message.hpp, driver_lease.hpp, command_watchdog.hpp, proximity.hpp, haptic_cues.hpp,
// downlink_latency.hpp, path_progress.hpp, scan_points.hpp; the server: station_server.hpp).
//
// At start it listens on address:port (127.0.0.1:8080; port 0: any free one) and logs the page's
// URL with the access token (`token`, or 128 random bits): http://<address>:<port>/?token=<token>.
// Every page that holds the token may watch; one at a time drives (the first to take control).
//
// Publishes, each on a command from the driver's page:
//   cmd_vel/teleop (geometry_msgs/Twist)            drive, 20 Hz while held; one zero when the
//   arm/twist (geometry_msgs/TwistStamped)          arm_twist  } stream stops for
//                                                               } command_timeout_s, the driver's
//                                                               } socket closes or the driver
//                                                               changes
//   arm/pose_goal (geometry_msgs/PoseStamped)       arm_pose, arm_named (named_poses)
//   gripper/command, base_gripper/command (mavi_msgs/GripperCommand)
//   hmd/orientation (geometry_msgs/QuaternionStamped)  head, the user's head in base_link
//   goal_pose (geometry_msgs/PoseStamped, map)      goal
//   navigation/cancel (std_msgs/Bool)               cancel
//   estop (std_msgs/Bool, latched)                  estop: engaged by any page, released by the
//   driver headset/downlink_latency (std_msgs/Float64)     1 Hz: the median capture-to-paint
//   latency the
//                                                   driver's page reports
// Subscribes, for the pages: map, pose, scan, tf_static (the laser's mount), plan,
// navigation/status, goal_pose, arm/status, arm/wrench, gripper/state, base_gripper/state,
// ptru/state, range/ultrasonic_<n> and collision_monitor/state (the proximity ring, the haptic
// cues), diagnostics, estop; and the video, headset/{left,right}/image_raw (their capture stamps
// from headset/view_capture) and stereo/{left,right}/image_raw, each subscribed once a page first
// watches it (a headset view is computed only while subscribed) and encoded to JPEG once per
// picture while some page watches it, the frame shared by all of them.
//
// The networking runs on the server's own thread; it parses each control message there (and
// answers `time` at once, for the clock sync), then posts the command to this component's
// executor. Diagnostics values: rejected_messages, clients, frames_encoded, encode_ms (the mean
// JPEG encode of the last second), frames_replaced (pictures a slow page skipped).
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.hpp"
#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "geometry_msgs/msg/WrenchStamped.hpp"
#include "mavi/codec/jpeg_encoder.hpp"
#include "mavi/collision_monitor/laser_mount.hpp"
#include "mavi/collision_monitor/obstacle_sensors.hpp"
#include "mavi/geometry/time_conversions.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/station/binary_frame.hpp"
#include "mavi/station/command_watchdog.hpp"
#include "mavi/station/control_message.hpp"
#include "mavi/station/downlink_latency.hpp"
#include "mavi/station/driver_lease.hpp"
#include "mavi/station/haptic_cues.hpp"
#include "mavi/station/named_poses.hpp"
#include "mavi/station/path_progress.hpp"
#include "mavi/station/proximity.hpp"
#include "mavi/station/scan_points.hpp"
#include "mavi/station/station_server.hpp"
#include "mavi/station/token.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/PtruState.hpp"
#include "mavi_msgs/msg/ViewCapture.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "page_messages.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "sensor_msgs/msg/Range.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/Float64.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::station {
namespace {

// Its topics, declared once: they create the endpoints and describe() lists them.
const auto kDrive = publishes<geometry_msgs::msg::Twist>("cmd_vel/teleop", Qos::reliable(10),
                                                         "20 Hz while the page drives",
                                                         "drive; one zero when its stream stops");
const auto kArmTwist = publishes<geometry_msgs::msg::TwistStamped>(
    "arm/twist", Qos::reliable(10), "20 Hz while the page jogs",
    "arm_twist, base_link; one zero when its stream stops");
const auto kArmPose = publishes<geometry_msgs::msg::PoseStamped>(
    "arm/pose_goal", Qos::reliable(10), "on command", "arm_pose, arm_named: base_link");
const auto kGripperCommand = publishes<mavi_msgs::msg::GripperCommand>(
    "<gripper>/command", Qos::reliable(10), "on command", "gripper and base_gripper");
const auto kHmd = publishes<geometry_msgs::msg::QuaternionStamped>(
    "hmd/orientation", Qos::sensor_data(), "as the page sends (60-90 Hz in XR)",
    "head: the user's head in base_link, stamped at measurement");
const auto kGoalOut = publishes<geometry_msgs::msg::PoseStamped>("goal_pose", Qos::reliable(10),
                                                                 "on command", "goal: in map");
const auto kCancel = publishes<std_msgs::msg::Bool>("navigation/cancel", Qos::reliable(10),
                                                    "on command", "cancel: true");
// The emergency stop. Until the robot side declares the topic once (it obeys it in
// mavi::Locomotion, mavi::Manipulator, mavi::Ptru and mavi::Navigator), it is declared here as
// the issue gives it: std_msgs/Bool, reliable, transient-local, depth 1.
const auto kEstopOut = publishes<std_msgs::msg::Bool>(
    "estop", Qos::latched(1), "on command", "latched: true from any page, false from the driver");
const auto kDownlink = publishes<std_msgs::msg::Float64>(
    "headset/downlink_latency", Qos::reliable(5), "1 Hz while the driver's page paints video",
    "capture to paint, s: the median of the last second");

const auto kMap = subscribes<nav_msgs::msg::OccupancyGrid>("map", Qos::latched(1), "latched",
                                                           "drawn on the page");
const auto kPose = subscribes<geometry_msgs::msg::PoseWithCovarianceStamped>(
    "pose", Qos::reliable(10), "per scan processed", "base_link in map");
const auto kScan =
    subscribes<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data(), "10 Hz", "drawn in map");
const auto kTfStatic = subscribes<tf2_msgs::msg::TFMessage>(
    "tf_static", Qos::latched(10), "latched", "base_link -> the scan's frame");
const auto kPlan =
    subscribes<nav_msgs::msg::Path>("plan", Qos::latched(1), "per plan", "drawn; distance left");
const auto kNavStatus =
    subscribes<std_msgs::msg::String>("navigation/status", Qos::latched(1), "on change", "shown");
const auto kGoalIn = subscribes<geometry_msgs::msg::PoseStamped>(
    "goal_pose", Qos::reliable(10), "any", "every goal, from any source, drawn");
const auto kArmStatus = subscribes<mavi_msgs::msg::ArmStatus>("arm/status", Qos::latched(1),
                                                              "on change, 10 Hz moving", "shown");
const auto kWrench = subscribes<geometry_msgs::msg::WrenchStamped>(
    "arm/wrench", Qos::sensor_data(), "100 Hz", "the arrow at the tool; the contact cue");
const auto kGripperState = subscribes<mavi_msgs::msg::GripperState>(
    "<gripper>/state", Qos::latched(1), "on change, 10 Hz", "gripper and base_gripper; grasp cue");
const auto kPtru = subscribes<mavi_msgs::msg::PtruState>("ptru/state", Qos::sensor_data(), "100 Hz",
                                                         "the head's angles, shown");
const auto kRange = subscribes<sensor_msgs::msg::Range>(
    "range/ultrasonic_<n>", Qos::sensor_data(), "25 Hz each",
    "the proximity ring, for each ultrasonic_<n> of the robot description");
const auto kCollisionState = subscribes<std_msgs::msg::String>(
    "collision_monitor/state", Qos::latched(1), "on change", "shown; the slow cue");
const auto kDiagnostics = subscribes<diagnostic_msgs::msg::DiagnosticArray>(
    "diagnostics", Qos::reliable(10), "1 Hz per process", "the state panel");
const auto kEstopIn = subscribes<std_msgs::msg::Bool>("estop", Qos::latched(1), "on change",
                                                      "shown, from any source");
const auto kViewCapture =
    subscribes<mavi_msgs::msg::ViewCapture>("headset/view_capture", Qos::reliable(10),
                                            "per view pair", "each headset view's capture stamp");
const auto kVideo =
    subscribes<sensor_msgs::msg::Image>("<stream>/image_raw", Qos::sensor_data(), "30 Hz",
                                        "headset/{left,right}, stereo/{left,right}: rgb8")
        .when("once a page watches that stream");

// The video streams the pages may watch, in the protocol's names; each is <name>/image_raw.
const std::vector<std::string> kStreams = {"headset/left", "headset/right", "stereo/left",
                                           "stereo/right"};

double yaw_of(double w, double x, double y, double z) {
  return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

}  // namespace

class OperatorStationComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit OperatorStationComponent(ComponentContext& context);
  void on_start() override;
  void on_stop() override;

 private:
  struct Page {
    std::set<std::size_t> streams;  // indices into kStreams
  };
  struct Stream {
    std::shared_ptr<Subscription<sensor_msgs::msg::Image>> subscription;  // once first watched
    std::uint64_t seq = 0;
  };

  // On the server's thread.
  void parse_on_io(ClientId client, const std::string& text);
  void refuse(ClientId client, const std::optional<std::string>& for_type,
              const std::string& reason);
  // On the executor.
  void opened(ClientId client);
  void closed(ClientId client);
  void handle(ClientId client, const ControlCommand& command);
  void control(ClientId client, const ControlRequest& request);
  void watch(ClientId client, const VideoSelect& select);
  void driver_changed();
  void on_image(std::size_t stream, const sensor_msgs::msg::Image& m);
  void on_map(const nav_msgs::msg::OccupancyGrid& m);
  void on_scan(const sensor_msgs::msg::LaserScan& m);
  void on_nav_status(const std::string& status);
  void publish_drive(double vx, double vy, double wz);
  void publish_arm_twist(const ArmTwist& t);
  void publish_arm_pose(double x, double y, double z, double roll, double pitch, double yaw);
  void deadman();
  void tick();
  void cue(const std::optional<HapticCue>& c);
  void send(ClientId client, std::string text) { server_->send_text(client, std::move(text)); }
  void broadcast(const std::string& text);
  const std::optional<collision_monitor::PlanarLaserMount>& laser_mount(const std::string& frame);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  const ControlLimits limits_;
  const std::vector<NamedPose> named_poses_;
  ParseContext parse_context_;  // its `now` set per message, on the server's thread
  const std::string token_;
  std::string web_root_;
  const robot::RobotDescription description_;
  collision_monitor::CollisionMonitorParams footprint_;
  collision_monitor::ObstacleSensors sensors_;
  HapticCues haptics_;
  CommandWatchdog drive_watchdog_, arm_watchdog_;
  DownlinkLatency downlink_latency_;
  DriverLease lease_;
  std::map<ClientId, Page> pages_;
  std::vector<Stream> streams_{kStreams.size()};
  codec::JpegEncoder jpeg_;
  std::vector<std::uint8_t> jpeg_out_;
  std::map<std::int64_t, double> view_captures_;  // a view's stamp (ns) -> its capture (s)
  std::atomic<std::uint64_t> rejected_{0};

  // The newest of what the pages are shown.
  std::shared_ptr<const std::vector<std::uint8_t>> map_frame_;
  std::optional<Pose2D> pose_;
  double pose_stamp_ = 0;
  bool pose_fresh_ = false;
  std::shared_ptr<const sensor_msgs::msg::LaserScan> scan_;
  bool scan_fresh_ = false;
  robot::TransformTree static_frames_;
  std::map<std::string, std::optional<collision_monitor::PlanarLaserMount>> laser_mounts_;
  std::vector<PathPoint> plan_;
  std::optional<Pose2D> goal_;
  std::string nav_status_ = "unknown";
  std::optional<std::string> arm_text_;
  std::map<std::string, std::string> gripper_text_;
  std::optional<std::string> wrench_text_, ptru_text_;
  std::string collision_state_ = "unknown";
  std::map<std::string, diagnostic_msgs::msg::DiagnosticStatus> devices_;
  bool estop_ = false;
  std::uint64_t ticks_ = 0, frames_encoded_ = 0;
  double encode_s_ = 0;
  int encodes_ = 0;

  std::shared_ptr<Publisher<geometry_msgs::msg::Twist>> drive_;
  std::shared_ptr<Publisher<geometry_msgs::msg::TwistStamped>> arm_twist_;
  std::shared_ptr<Publisher<geometry_msgs::msg::PoseStamped>> arm_pose_, goal_out_;
  std::map<std::string, std::shared_ptr<Publisher<mavi_msgs::msg::GripperCommand>>> grippers_;
  std::shared_ptr<Publisher<geometry_msgs::msg::QuaternionStamped>> hmd_;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> cancel_, estop_out_;
  std::shared_ptr<Publisher<std_msgs::msg::Float64>> downlink_;
  std::vector<std::shared_ptr<void>> subscriptions_;
  std::unique_ptr<StationServer> server_;  // last: its thread calls into everything above
};

ComponentDescription OperatorStationComponent::describe() {
  ComponentDescription d;
  d.summary =
      "the operator's station: serves the web page and bridges it to the robot (video, drive, "
      "navigate, arm, head, proximity, haptics, emergency stop)";
  d.parameters
      .declare("address", "127.0.0.1",
               {.description = "where to listen (0.0.0.0: every interface; the token guards it)"})
      .declare("port", 8080, {.description = "TCP port; 0: any free one", .min = 0, .max = 65535})
      .declare("token", "",
               {.description = "the access token (at least 16 characters); empty: 128 random bits"})
      .declare("web_root", MAVI_STATION_WEB_ROOT,
               {.description = "the page's files (relative: looked up as params files are)"})
      .declare("named_poses", "station.yaml",
               {.description = "a file with the arm's named poses (arm_named)"})
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the footprint and the ultrasonic mounts"})
      .declare("max_linear_speed", 0.5,
               {.unit = "m/s", .description = "drive: each of |vx|, |vy|", .min = 0, .max = 5})
      .declare("max_angular_speed", 1.5,
               {.unit = "rad/s", .description = "drive: |wz|", .min = 0, .max = 10})
      .declare(
          "max_arm_linear_speed", 0.2,
          {.unit = "m/s", .description = "arm_twist: each of |vx|, |vy|, |vz|", .min = 0, .max = 2})
      .declare("max_arm_angular_speed", 1.0,
               {.unit = "rad/s",
                .description = "arm_twist: each of |wx|, |wy|, |wz|",
                .min = 0,
                .max = 10})
      .declare("max_gripper_force", 40.0,
               {.unit = "N",
                .description = "gripper: the force a page may ask for",
                .min = 0,
                .max = 200})
      .declare("command_timeout_s", 0.25,
               {.unit = "s",
                .description = "drive and arm_twist: silence this long publishes one zero",
                .min = 0.05,
                .max = 5})
      .declare("jpeg_quality", 80, {.description = "of the video", .min = 1, .max = 100})
      .declare("contact_force_n", 5.0,
               {.unit = "N",
                .description = "the contact cue: the force at the tool above this",
                .min = 0.1,
                .max = 500});
  d.topics = {kDrive.describe(),        kArmTwist.describe(),
              kArmPose.describe(),      kGripperCommand.describe(),
              kHmd.describe(),          kGoalOut.describe(),
              kCancel.describe(),       kEstopOut.describe(),
              kDownlink.describe(),     kMap.describe(),
              kPose.describe(),         kScan.describe(),
              kTfStatic.describe(),     kPlan.describe(),
              kNavStatus.describe(),    kGoalIn.describe(),
              kArmStatus.describe(),    kWrench.describe(),
              kGripperState.describe(), kPtru.describe(),
              kRange.describe(),        kCollisionState.describe(),
              kDiagnostics.describe(),  kEstopIn.describe(),
              kViewCapture.describe(),  kVideo.describe()};
  return d;
}

namespace {

std::string station_token(const std::string& configured) {
  if (configured.empty()) return generate_token();
  if (configured.size() < 16)
    throw std::invalid_argument("token: at least 16 characters (or empty: one is generated)");
  for (const char c : configured)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_')
      throw std::invalid_argument("token: letters, digits, '-' and '_' only (it goes in a URL)");
  return configured;
}

std::string find_web_root(const std::string& name) {
  namespace fs = std::filesystem;
  if (fs::path(name).is_absolute() || fs::exists(name)) return name;
  const fs::path in_params = fs::path(params_dir()) / name;
  return fs::exists(in_params) ? in_params.string() : name;
}

}  // namespace

OperatorStationComponent::OperatorStationComponent(ComponentContext& context)
    : Component(context),
      limits_{.max_linear_speed = params().get<double>("max_linear_speed"),
              .max_angular_speed = params().get<double>("max_angular_speed"),
              .max_arm_linear_speed = params().get<double>("max_arm_linear_speed"),
              .max_arm_angular_speed = params().get<double>("max_arm_angular_speed"),
              .max_gripper_force = params().get<double>("max_gripper_force")},
      named_poses_(load_named_poses(
          find_params_file(params().get<std::string>("named_poses"), "named_poses"))),
      token_(station_token(params().get<std::string>("token"))),
      web_root_(find_web_root(params().get<std::string>("web_root"))),
      description_(robot::RobotDescription::load(
          find_params_file(params().get<std::string>("urdf_file"), "urdf_file"))),
      footprint_([&] {
        collision_monitor::CollisionMonitorParams f;
        if (description_.footprint().half_length > 0) {
          f.half_length = description_.footprint().half_length;
          f.half_width = description_.footprint().half_width;
        }
        return f;
      }()),
      sensors_({}, footprint_, description_.numbered_mounts("ultrasonic_")),
      haptics_(HapticParams{.contact_force_n = params().get<double>("contact_force_n")}),
      drive_watchdog_(params().get<double>("command_timeout_s")),
      arm_watchdog_(params().get<double>("command_timeout_s")),
      jpeg_(codec::JpegEncoderOptions{.quality = params().get<int>("jpeg_quality")}) {
  parse_context_.limits = limits_;
  parse_context_.streams = kStreams;
  for (const NamedPose& p : named_poses_) parse_context_.named_poses.push_back(p.name);

  drive_ = context.create_publisher(kDrive);
  arm_twist_ = context.create_publisher(kArmTwist);
  arm_pose_ = context.create_publisher(kArmPose);
  for (const std::string gripper : {"gripper", "base_gripper"})
    grippers_[gripper] = context.create_publisher(kGripperCommand, gripper);
  hmd_ = context.create_publisher(kHmd);
  goal_out_ = context.create_publisher(kGoalOut);
  cancel_ = context.create_publisher(kCancel);
  estop_out_ = context.create_publisher(kEstopOut);
  downlink_ = context.create_publisher(kDownlink);

  const auto keep = [this](auto subscription) { subscriptions_.push_back(subscription); };
  keep(context.create_subscription(
      kMap, [this](std::shared_ptr<const nav_msgs::msg::OccupancyGrid> m) { on_map(*m); }));
  keep(context.create_subscription(
      kPose, [this](std::shared_ptr<const geometry_msgs::msg::PoseWithCovarianceStamped> m) {
        const auto& p = m->pose().pose();
        const auto& q = p.orientation();
        pose_ = Pose2D{p.position().x(), p.position().y(), yaw_of(q.w(), q.x(), q.y(), q.z())};
        pose_stamp_ = seconds(m->header().stamp());
        pose_fresh_ = true;
      }));
  keep(context.create_subscription(kScan,
                                   [this](std::shared_ptr<const sensor_msgs::msg::LaserScan> m) {
                                     on_scan(*m);
                                     scan_ = std::move(m);
                                     scan_fresh_ = true;
                                   }));
  keep(context.create_subscription(
      kTfStatic, [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
        robot::add_transforms(static_frames_, *m);
        laser_mounts_.clear();  // looked up again: a mount may have changed
      }));
  keep(context.create_subscription(kPlan, [this](std::shared_ptr<const nav_msgs::msg::Path> m) {
    plan_.clear();
    for (const auto& p : m->poses())
      plan_.push_back({p.pose().position().x(), p.pose().position().y()});
    broadcast(plan_json(plan_));
  }));
  keep(context.create_subscription(
      kNavStatus,
      [this](std::shared_ptr<const std_msgs::msg::String> m) { on_nav_status(m->data()); }));
  keep(context.create_subscription(
      kGoalIn, [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) {
        const auto& p = m->pose();
        const auto& q = p.orientation();
        goal_ = Pose2D{p.position().x(), p.position().y(), yaw_of(q.w(), q.x(), q.y(), q.z())};
        broadcast(goal_json(goal_));
      }));
  keep(context.create_subscription(kArmStatus,
                                   [this](std::shared_ptr<const mavi_msgs::msg::ArmStatus> m) {
                                     std::string text = arm_json(*m);
                                     if (arm_text_ == text)
                                       return;  // on change (10 Hz while moving repeats it)
                                     arm_text_ = text;
                                     broadcast(text);
                                   }));
  keep(context.create_subscription(
      kWrench, [this](std::shared_ptr<const geometry_msgs::msg::WrenchStamped> m) {
        const auto& f = m->wrench().force();
        const auto& t = m->wrench().torque();
        wrench_text_ = wrench_json(f.x(), f.y(), f.z(), t.x(), t.y(), t.z());
        cue(haptics_.wrench(now_s(), std::sqrt(f.x() * f.x() + f.y() * f.y() + f.z() * f.z())));
      }));
  for (const std::string gripper : {"gripper", "base_gripper"}) {
    keep(context.create_subscription(
        kGripperState,
        [this, gripper](std::shared_ptr<const mavi_msgs::msg::GripperState> m) {
          cue(haptics_.gripper(gripper, m->grasped()));
          std::string text = gripper_json(gripper, *m);
          if (gripper_text_[gripper] == text) return;
          gripper_text_[gripper] = text;
          broadcast(text);
        },
        gripper));
  }
  keep(context.create_subscription(
      kPtru,
      [this](std::shared_ptr<const mavi_msgs::msg::PtruState> m) { ptru_text_ = ptru_json(*m); }));
  const auto& mounts = sensors_.ultrasonic_mounts();
  for (std::size_t n = 0; n < mounts.size(); ++n) {
    keep(context.create_subscription(
        kRange,
        [this, n](std::shared_ptr<const sensor_msgs::msg::Range> m) {
          sensors_.add_range(now_s(), n, m->range(), m->field_of_view(), m->min_range());
        },
        std::to_string(n)));
  }
  keep(context.create_subscription(kCollisionState,
                                   [this](std::shared_ptr<const std_msgs::msg::String> m) {
                                     collision_state_ = m->data();
                                     haptics_.collision_state(collision_state_);
                                   }));
  keep(context.create_subscription(
      kDiagnostics, [this](std::shared_ptr<const diagnostic_msgs::msg::DiagnosticArray> m) {
        for (const auto& s : m->status()) devices_[s.name()] = s;
      }));
  keep(context.create_subscription(kEstopIn, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
    if (m->data() == estop_) return;
    estop_ = m->data();
    broadcast(estop_json(estop_));
  }));
  keep(context.create_subscription(
      kViewCapture, [this](std::shared_ptr<const mavi_msgs::msg::ViewCapture> m) {
        view_captures_[to_ns(time_point_from_msg<Time>(m->header().stamp()))] =
            seconds(m->capture_stamp());
        while (view_captures_.size() > 64) view_captures_.erase(view_captures_.begin());
      }));

  // The dead-man at 50 Hz: a zero within 20 ms of the timeout.
  context.create_timer(std::chrono::milliseconds(20), [this] { deadman(); });
  context.create_timer(std::chrono::milliseconds(100), [this] { tick(); });

  ServerOptions options;
  options.address = params().get<std::string>("address");
  options.port = static_cast<std::uint16_t>(params().get<int>("port"));
  options.token = token_;
  options.web_root = web_root_;
  ServerHandlers handlers;
  Executor& executor = context.executor();
  handlers.opened = [this, &executor](ClientId c) { executor.post([this, c] { opened(c); }); };
  handlers.closed = [this, &executor](ClientId c) { executor.post([this, c] { closed(c); }); };
  handlers.text = [this](ClientId c, std::string text) { parse_on_io(c, text); };
  handlers.refused = [this](ClientId c, std::string reason) { refuse(c, std::nullopt, reason); };
  handlers.warn = [this](const std::string& what) { log().warn(what); };
  server_ = std::make_unique<StationServer>(std::move(options), std::move(handlers));
  context.diagnostics().set_value("rejected_messages", 0.0);
  context.diagnostics().set_value("clients", 0.0);
}

void OperatorStationComponent::on_start() {
  server_->start();
  const std::string url = "http://" + params().get<std::string>("address") + ":" +
                          std::to_string(server_->port()) + "/?token=" + token_;
  log().info("operator station: " + url);
  context().diagnostics().set_value("port", static_cast<double>(server_->port()));
  if (!server_->web_root_valid())
    log().error("web root '" + web_root_ +
                "' is no directory: the page will not load (the WebSocket still serves)");
  // Also on stdout, alone on its line, for whoever starts it (make run) to open or to read.
  std::printf("operator station: %s\n", url.c_str());
  std::fflush(stdout);
}

void OperatorStationComponent::on_stop() { server_->stop(); }

void OperatorStationComponent::parse_on_io(ClientId client, const std::string& text) {
  ParseContext c = parse_context_;  // a copy: this thread's own `now`
  c.now = now_s();
  ParseResult r = parse_control_message(text, c);
  if (!r.ok()) {
    refuse(client, r.type, r.reason);
    return;
  }
  if (const auto* t = std::get_if<TimeSync>(&*r.command)) {
    // Answered here, at once: a picture being encoded on the executor must not lengthen one leg.
    server_->send_text(client, time_json(t->t0, now_s()));
    return;
  }
  context().executor().post(
      [this, client, command = std::move(*r.command)] { handle(client, command); });
}

void OperatorStationComponent::refuse(ClientId client, const std::optional<std::string>& for_type,
                                      const std::string& reason) {
  const std::uint64_t n = ++rejected_;
  context().diagnostics().set_value("rejected_messages", static_cast<double>(n));
  server_->send_text(client, error_json(for_type, reason));
}

void OperatorStationComponent::broadcast(const std::string& text) {
  for (const auto& [client, page] : pages_) send(client, text);
}

void OperatorStationComponent::opened(ClientId client) {
  pages_[client] = Page{};
  lease_.connect(client);
  send(client, welcome_json({client, now_s(), parse_context_.named_poses, kStreams, limits_}));
  for (const auto& [id, page] : pages_)
    send(id, control_json(lease_.driver(), id, lease_.clients()));
  send(client, estop_json(estop_));
  if (map_frame_) server_->send_frame(client, "map", map_frame_);
  send(client, plan_json(plan_));
  send(client, goal_json(goal_));
  send(client,
       nav_json(nav_status_, pose_ ? distance_left(plan_, pose_->x, pose_->y) : std::nullopt));
  if (arm_text_) send(client, *arm_text_);
  for (const auto& [name, text] : gripper_text_) send(client, text);
  context().diagnostics().set_value("clients", static_cast<double>(pages_.size()));
  log().info(str("page ", client, " connected (", pages_.size(), " now)"));
}

void OperatorStationComponent::closed(ClientId client) {
  pages_.erase(client);
  const bool drove = lease_.disconnect(client).changed;
  if (drove) driver_changed();
  for (const auto& [id, page] : pages_)
    send(id, control_json(lease_.driver(), id, lease_.clients()));
  context().diagnostics().set_value("clients", static_cast<double>(pages_.size()));
  log().info(
      str("page ", client, " gone", drove ? " (it drove)" : "", " (", pages_.size(), " now)"));
}

void OperatorStationComponent::driver_changed() {
  // Whoever drove has no say any more: what its streams were doing stops now.
  if (drive_watchdog_.cut()) publish_drive(0, 0, 0);
  if (arm_watchdog_.cut()) publish_arm_twist({0, 0, 0, 0, 0, 0});
}

void OperatorStationComponent::handle(ClientId client, const ControlCommand& command) {
  if (!pages_.count(client)) return;  // gone meanwhile
  if (needs_driver(command) && !lease_.drives(client)) {
    refuse(client, std::string(type_name(command)), lease_.who_drives(client));
    return;
  }
  const double now = now_s();
  std::visit(
      [&](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, TimeSync>) {
          send(client, time_json(c.t0, now));
        } else if constexpr (std::is_same_v<T, VideoSelect>) {
          watch(client, c);
        } else if constexpr (std::is_same_v<T, Painted>) {
          if (lease_.drives(client)) downlink_latency_.add(now, c.paint - c.stamp);
        } else if constexpr (std::is_same_v<T, Drive>) {
          drive_watchdog_.command(now, c.vx != 0 || c.vy != 0 || c.wz != 0);
          publish_drive(c.vx, c.vy, c.wz);
        } else if constexpr (std::is_same_v<T, ArmTwist>) {
          arm_watchdog_.command(
              now, c.vx != 0 || c.vy != 0 || c.vz != 0 || c.wx != 0 || c.wy != 0 || c.wz != 0);
          publish_arm_twist(c);
        } else if constexpr (std::is_same_v<T, ArmPoseGoal>) {
          publish_arm_pose(c.x, c.y, c.z, c.roll, c.pitch, c.yaw);
        } else if constexpr (std::is_same_v<T, ArmNamed>) {
          for (const NamedPose& p : named_poses_)
            if (p.name == c.name) publish_arm_pose(p.x, p.y, p.z, p.roll, p.pitch, p.yaw);
        } else if constexpr (std::is_same_v<T, GripperAction>) {
          auto m = std::make_unique<mavi_msgs::msg::GripperCommand>();
          stamp(m->header(), context().now(), "");
          m->action(c.close ? mavi_msgs::msg::GripperCommand_Constants::CLOSE
                            : mavi_msgs::msg::GripperCommand_Constants::OPEN);
          m->max_force(c.force);
          grippers_.at(c.gripper)->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, HeadOrientation>) {
          auto m = std::make_unique<geometry_msgs::msg::QuaternionStamped>();
          m->header().stamp(time_msg_from_seconds(c.stamp));
          m->header().frame_id("base_link");
          m->quaternion().w(c.qw);
          m->quaternion().x(c.qx);
          m->quaternion().y(c.qy);
          m->quaternion().z(c.qz);
          hmd_->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, NavGoal>) {
          auto m = std::make_unique<geometry_msgs::msg::PoseStamped>();
          stamp(m->header(), context().now(), "map");
          m->pose().position().x(c.x);
          m->pose().position().y(c.y);
          m->pose().orientation().w(std::cos(c.yaw / 2));
          m->pose().orientation().z(std::sin(c.yaw / 2));
          goal_out_->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, NavCancel>) {
          auto m = std::make_unique<std_msgs::msg::Bool>();
          m->data(true);
          cancel_->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, Estop>) {
          auto m = std::make_unique<std_msgs::msg::Bool>();
          m->data(c.engaged);
          estop_out_->publish(std::move(m));
          if (c.engaged) log().warn(str("emergency stop engaged by page ", client));
        } else if constexpr (std::is_same_v<T, ControlRequest>) {
          control(client, c);
        }
      },
      command);
}

void OperatorStationComponent::control(ClientId client, const ControlRequest& request) {
  DriverLease::Outcome o;
  switch (request.action) {
    case ControlRequest::Action::kTake:
      o = lease_.take(client);
      break;
    case ControlRequest::Action::kRelease:
      o = lease_.release(client);
      break;
    case ControlRequest::Action::kHandOver:
      o = lease_.hand_over(client, request.to);
      break;
  }
  if (!o.ok) {
    refuse(client, std::string("control"), o.reason);
    return;
  }
  if (!o.changed) return;
  driver_changed();
  for (const auto& [id, page] : pages_)
    send(id, control_json(lease_.driver(), id, lease_.clients()));
  log().info(lease_.driver() ? str("page ", *lease_.driver(), " drives") : str("nobody drives"));
}

void OperatorStationComponent::watch(ClientId client, const VideoSelect& select) {
  Page& page = pages_.at(client);
  page.streams.clear();
  for (const std::string& name : select.streams) {
    const std::size_t i = static_cast<std::size_t>(
        std::find(kStreams.begin(), kStreams.end(), name) - kStreams.begin());
    page.streams.insert(i);
    if (!streams_[i].subscription)
      streams_[i].subscription = context().create_subscription(
          kVideo, [this, i](std::shared_ptr<const sensor_msgs::msg::Image> m) { on_image(i, *m); },
          name);
  }
}

void OperatorStationComponent::on_image(std::size_t stream, const sensor_msgs::msg::Image& m) {
  std::vector<ClientId> watching;
  for (const auto& [id, page] : pages_)
    if (page.streams.count(stream)) watching.push_back(id);
  if (watching.empty()) return;  // nobody watches: no encode
  if (m.encoding() != "rgb8" || m.data().size() != std::size_t{m.width()} * m.height() * 3 ||
      m.step() != m.width() * 3)
    return;
  // A headset view's capture: from headset/view_capture, by the view's stamp; a raw camera's is
  // its own stamp.
  double capture = seconds(m.header().stamp());
  if (stream < 2) {
    const auto it = view_captures_.find(to_ns(time_point_from_msg<Time>(m.header().stamp())));
    if (it != view_captures_.end()) capture = it->second;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const codec::JpegResult r = jpeg_.encode(std::span(m.data()), static_cast<int>(m.width()),
                                           static_cast<int>(m.height()), jpeg_out_);
  encode_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++encodes_;
  if (!r) {
    log().warn("a picture that does not encode: " + r.message);
    return;
  }
  ++frames_encoded_;
  const std::string& name = kStreams[stream];
  auto frame = std::make_shared<const std::vector<std::uint8_t>>(
      encode_frame(FrameKind::kVideo,
                   video_meta_json(name, capture, ++streams_[stream].seq,
                                   static_cast<int>(m.width()), static_cast<int>(m.height())),
                   jpeg_out_));
  for (const ClientId id : watching) server_->send_frame(id, name, frame);
}

void OperatorStationComponent::on_map(const nav_msgs::msg::OccupancyGrid& m) {
  const auto& info = m.info();
  if (m.data().size() != std::size_t{info.width()} * info.height()) return;
  const auto& o = info.origin();
  const Pose2D origin{
      o.position().x(), o.position().y(),
      yaw_of(o.orientation().w(), o.orientation().x(), o.orientation().y(), o.orientation().z())};
  const auto* cells = reinterpret_cast<const std::uint8_t*>(m.data().data());
  map_frame_ = std::make_shared<const std::vector<std::uint8_t>>(
      encode_frame(FrameKind::kMap,
                   map_meta_json(static_cast<int>(info.width()), static_cast<int>(info.height()),
                                 info.resolution(), origin, seconds(m.header().stamp())),
                   std::span<const std::uint8_t>(cells, m.data().size())));
  for (const auto& [id, page] : pages_) server_->send_frame(id, "map", map_frame_);
}

const std::optional<collision_monitor::PlanarLaserMount>& OperatorStationComponent::laser_mount(
    const std::string& frame) {
  const auto known = laser_mounts_.find(frame);
  if (known != laser_mounts_.end()) return known->second;
  std::optional<collision_monitor::PlanarLaserMount> mount;
  if (const auto t = static_frames_.lookup("base_link", frame))
    mount = collision_monitor::planar_laser_mount(*t);
  return laser_mounts_.emplace(frame, mount).first->second;
}

void OperatorStationComponent::on_scan(const sensor_msgs::msg::LaserScan& m) {
  const auto& mount = laser_mount(m.header().frame_id());
  if (!mount) return;
  sensors_.add_scan(now_s(), m.ranges(), m.angle_min(), m.angle_increment(), m.range_min(),
                    m.range_max(), mount->x, mount->y, mount->yaw);
}

void OperatorStationComponent::on_nav_status(const std::string& status) {
  nav_status_ = status;
  // Navigation ended (reached, failed, cancelled, idle): its goal is no goal any more.
  if (status != "planning" && status != "following" && goal_) {
    goal_.reset();
    broadcast(goal_json(goal_));
  }
  broadcast(nav_json(status, pose_ ? distance_left(plan_, pose_->x, pose_->y) : std::nullopt));
}

void OperatorStationComponent::publish_drive(double vx, double vy, double wz) {
  auto m = std::make_unique<geometry_msgs::msg::Twist>();
  m->linear().x(vx);
  m->linear().y(vy);
  m->angular().z(wz);
  drive_->publish(std::move(m));
}

void OperatorStationComponent::publish_arm_twist(const ArmTwist& t) {
  auto m = std::make_unique<geometry_msgs::msg::TwistStamped>();
  stamp(m->header(), context().now(), "base_link");
  m->twist().linear().x(t.vx);
  m->twist().linear().y(t.vy);
  m->twist().linear().z(t.vz);
  m->twist().angular().x(t.wx);
  m->twist().angular().y(t.wy);
  m->twist().angular().z(t.wz);
  arm_twist_->publish(std::move(m));
}

void OperatorStationComponent::publish_arm_pose(double x, double y, double z, double roll,
                                                double pitch, double yaw) {
  auto m = std::make_unique<geometry_msgs::msg::PoseStamped>();
  stamp(m->header(), context().now(), "base_link");
  m->pose().position().x(x);
  m->pose().position().y(y);
  m->pose().position().z(z);
  const Quaternion q = tool_orientation(roll, pitch, yaw);
  m->pose().orientation().w(q.w);
  m->pose().orientation().x(q.x);
  m->pose().orientation().y(q.y);
  m->pose().orientation().z(q.z);
  arm_pose_->publish(std::move(m));
}

void OperatorStationComponent::deadman() {
  const double now = now_s();
  if (drive_watchdog_.expired(now)) publish_drive(0, 0, 0);
  if (arm_watchdog_.expired(now)) publish_arm_twist({0, 0, 0, 0, 0, 0});
}

void OperatorStationComponent::cue(const std::optional<HapticCue>& c) {
  if (c) broadcast(haptic_json(*c));
}

void OperatorStationComponent::tick() {
  ++ticks_;
  const double now = now_s();
  cue(haptics_.tick(now));
  if (pages_.empty()) return;
  // 10 Hz: pose, wrench, head, proximity.
  if (pose_ && pose_fresh_) broadcast(pose_json(*pose_, pose_stamp_));
  pose_fresh_ = false;
  if (wrench_text_) broadcast(*wrench_text_);
  wrench_text_.reset();
  if (ptru_text_) broadcast(*ptru_text_);
  ptru_text_.reset();
  broadcast(proximity_json(proximity_sectors(sensors_.points(now), footprint_), collision_state_));
  // 5 Hz: the scan in map.
  if (ticks_ % 2 == 0 && scan_ && scan_fresh_ && pose_) {
    scan_fresh_ = false;
    if (const auto& mount = laser_mount(scan_->header().frame_id())) {
      broadcast(scan_json(
          scan_points_in_map(scan_->ranges(), scan_->angle_min(), scan_->angle_increment(),
                             scan_->range_min(), scan_->range_max(),
                             {mount->x, mount->y, mount->yaw}, *pose_),
          seconds(scan_->header().stamp())));
    }
  }
  // 2 Hz while following: the distance left.
  if (ticks_ % 5 == 0 && nav_status_ == "following" && pose_)
    broadcast(nav_json(nav_status_, distance_left(plan_, pose_->x, pose_->y)));
  // 1 Hz: the state panel, the downlink latency, the station's own figures.
  if (ticks_ % 10 == 0) {
    std::vector<diagnostic_msgs::msg::DiagnosticStatus> devices;
    for (const auto& [name, s] : devices_) devices.push_back(s);
    broadcast(
        diagnostics_json(devices, battery_voltage(devices), {rejected_.load(), pages_.size()}));
    if (const auto latency = downlink_latency_.take_median(now)) {
      auto m = std::make_unique<std_msgs::msg::Float64>();
      m->data(*latency);
      downlink_->publish(std::move(m));
      context().diagnostics().set_value("downlink_latency_s", *latency);
    }
    const ServerStats s = server_->stats();
    context().diagnostics().set_value("frames_encoded", static_cast<double>(frames_encoded_));
    context().diagnostics().set_value("frames_replaced", static_cast<double>(s.frames_replaced));
    if (encodes_ > 0) context().diagnostics().set_value("encode_ms", 1000 * encode_s_ / encodes_);
    encode_s_ = 0;
    encodes_ = 0;
  }
}

static const RegisterComponent<OperatorStationComponent> kRegistration{"mavi::OperatorStation"};

}  // namespace mavi::station
