#pragma once
// mavi::OperatorStation — the operator's station on the client host: one web page, served here,
// bridged to the robot's topics. The wire protocol: components/station/PROTOCOL.md. The libraries
// (no DDS): control_message, driver_lease, command_watchdog, proximity, haptic_cues,
// downlink_latency, path_progress, scan_points, named_poses; the server: station_server.hpp.
//
// At start it listens on address:port and logs, and prints on stdout, the page's URL with the
// access token: http://<address>:<port>/?token=<token>. Every page with the token may watch; one
// at a time drives (the first to take control; handed over or released).
//
// Publishes (on a command from the driver's page, unless said):
//   cmd_vel/teleop            geometry_msgs/Twist             drive (20 Hz while held)
//   arm/twist                 geometry_msgs/TwistStamped      arm_twist (base_link)
//     both: one zero when the stream is silent for command_timeout_s, when the driver's socket
//     closes, or when the driver changes; then nothing until the next command
//   arm/pose_goal             geometry_msgs/PoseStamped       arm_pose, arm_named (base_link)
//   gripper/command, base_gripper/command  mavi_msgs/GripperCommand  gripper
//   hmd/orientation           geometry_msgs/QuaternionStamped head (base_link, stamped measured)
//   goal_pose                 geometry_msgs/PoseStamped       goal (map)
//   navigation/cancel         std_msgs/Bool                   cancel
//   estop                     std_msgs/Bool, latched          engaged by any page, released by
//                                                             the driver only
//   headset/downlink_latency  std_msgs/Float64, 1 Hz          the median capture-to-paint latency
//                                                             of the last second, from the
//                                                             driver's page's painted frames
// Subscribes, for the pages: map (latched; a binary frame), pose (base_link in map, 10 Hz to the
// pages), scan (5 Hz, in map) and tf_static (the laser's mount), plan, navigation/status (and the
// distance left, 2 Hz while following), goal_pose (from any source), arm/status, arm/wrench,
// gripper/state, base_gripper/state, ptru/state, range/ultrasonic_<n> (each ultrasonic_<n> of
// urdf_file) and collision_monitor/state (the proximity ring; the haptic cues), diagnostics (the
// state panel, 1 Hz), estop; the video: headset/{left,right}/image_raw (their capture stamps from
// headset/view_capture) and stereo/{left,right}/image_raw, each subscribed once a page first
// watches it (a headset view is only computed while subscribed), each picture encoded to JPEG
// once, and only while some page watches it, its frame shared by all of them.
//
// Parameters: address (127.0.0.1), port (8080; 0: any free one, see diagnostics `port`), token
// (empty: 128 random bits), web_root (components/station/web of this source tree; relative: as
// params files), named_poses (station.yaml), urdf_file (mavi.urdf: footprint, ultrasonic mounts),
// the limits max_linear_speed, max_angular_speed, max_arm_linear_speed, max_arm_angular_speed,
// max_gripper_force, command_timeout_s (0.25), jpeg_quality (80), contact_force_n (5).
//
// Threads: the networking runs on the server's own thread (<name>_net), which parses each control
// message (and answers `time` at once, for the clock sync), then posts the command to this
// component's executor. Diagnostics values: port, rejected_messages, clients, frames_encoded,
// encode_ms (the mean JPEG encode of the last second), frames_replaced (pictures a slow page
// skipped), downlink_latency_s.
#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mavi/collision_monitor/laser_mount.hpp"
#include "mavi/collision_monitor/obstacle_sensors.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/time.hpp"
#include "mavi/station/command_watchdog.hpp"
#include "mavi/station/control_message.hpp"
#include "mavi/station/downlink_latency.hpp"
#include "mavi/station/driver_lease.hpp"
#include "mavi/station/haptic_cues.hpp"
#include "mavi/station/named_poses.hpp"
#include "mavi/station/path_progress.hpp"
#include "mavi/station/scan_points.hpp"
#include "mavi/station/station_server.hpp"
#include "operator_station_ports.hpp"
#include "video_frames.hpp"

namespace mavi::station {

class OperatorStationComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit OperatorStationComponent(ComponentContext& context);
  void on_start() override;
  void on_stop() override;

 private:
  struct Page {
    std::set<std::size_t> streams;  // indices into ports::kStreams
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
  // Per stream of ports::kStreams: subscribed once a page first watches it.
  std::vector<std::shared_ptr<Subscription<sensor_msgs::msg::Image>>> video_{
      ports::kStreams.size()};
  VideoFrames frames_;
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
  std::set<std::string> warned_;  // what the log said once
  std::uint64_t ticks_ = 0;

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

}  // namespace mavi::station
