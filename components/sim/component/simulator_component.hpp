#pragma once
// mavi::Simulator — the embedded default hardware: every device of a bus layout behind a
// pseudo-terminal (the DCM's `port`), served with the timing of a real line by a thread of its own,
// and, unless `world` is empty, the simulated MAVI in its world (sim_world.hpp): the base moved by
// its wheel servos, the sensor modules fed from the true motion, and an RPLIDAR A2 behind a second
// pty at `lidar_link` (rplidar_emulator.hpp) for the lidar driver. The body (wheels, footprint,
// the lidar's, ultrasonics' and IMUs' mounts, the head, the stereo baseline, the arm) is the
// robot description's (`urdf_file`, robot_body.hpp); only the bus emulation reads the bus layout.
//
// Publishes  sim/ground_truth  nav_msgs/Odometry  the true pose and twist (frame map, child
//                                                  base_link), for tests and evaluation only
//            sim/arm_joints    sensor_msgs/JointState  the arm's and grippers' true positions
//            stereo/{left,right}/image_raw, .../camera_info, .../compressed, capture_orientation
//                              the head's cameras rendered from the true head pose
//                              (stereo_renderer.hpp), camera_rate_hz (stereo_publisher.hpp)
// Subscribes sim/snapshot       std_msgs/String     writes a top-down PNG (top_down_view.hpp) to
//                                                  the path given, or to `snapshot_path` if
//                                                  empty; also every `snapshot_period_s`
//            sim/obstacle      mavi_msgs/SimObstacle  a box put into (or taken out of) the world
//            sim/tool_push     geometry_msgs/WrenchStamped  a push on the arm's tool point
// Every topic is a port declared once in simulator_component.cpp (the cameras' in
// stereo_publisher.hpp), which describe() lists; without a world there are none.
// Logs a status line every `status_period_s`: simulated time, pose, speed, collisions, cameras.
// The standalone form of the bus alone is the mavi_sim_bus executable.
#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "geometry_msgs/msg/WrenchStamped.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/sim/bus_line_server.hpp"
#include "mavi/sim/rplidar_emulator.hpp"
#include "mavi/sim/sim_world.hpp"
#include "mavi/sim/simulated_bus.hpp"
#include "mavi/sim/stereo_renderer.hpp"
#include "mavi_msgs/msg/SimObstacle.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/String.hpp"
#include "stereo_publisher.hpp"

namespace mavi::sim {

class SimulatorComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit SimulatorComponent(ComponentContext& context);
  ~SimulatorComponent() override;

  void on_start() override;
  void on_stop() override;

 private:
  void publish_ground_truth();
  void log_status();
  void render_cameras(Time stamp);
  void camera_loop();
  void snapshot(const std::string& path);

  SimulatedBus bus_;
  std::unique_ptr<SimWorld> world_;  // null: the bus alone
  std::unique_ptr<BusLineServer> server_;
  std::unique_ptr<RplidarEmulator> lidar_;  // null without a world or a lidar link
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::thread lidar_thread_;
  std::shared_ptr<Publisher<nav_msgs::msg::Odometry>> ground_truth_;
  std::optional<manipulator::ArmDescription> arm_;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> arm_truth_;
  std::shared_ptr<Subscription<geometry_msgs::msg::WrenchStamped>> tool_push_;
  std::unique_ptr<StereoRenderer> renderer_;  // null: no cameras
  std::unique_ptr<camera::StereoPublisher> stereo_;
  RgbImage left_, right_;
  // The cameras render on a thread of their own (as real cameras expose on their own), so a 20 ms
  // frame does not hold up the 100 Hz ground truth; the timer only asks for a frame.
  std::thread camera_thread_;
  std::mutex camera_mutex_;
  std::condition_variable camera_cv_;
  std::optional<Time> camera_request_;
  bool camera_stop_ = false;
  std::uint64_t camera_dropped_ = 0;  // asked for while the previous one was still rendering
  double render_ms_sum_ = 0, render_ms_max_ = 0;
  std::uint64_t renders_ = 0;
  std::shared_ptr<Subscription<std_msgs::msg::String>> snapshot_requests_;
  std::shared_ptr<Subscription<mavi_msgs::msg::SimObstacle>> obstacles_;
  bool snapshot_logged_ = false;
  std::map<std::string, std::uint64_t> last_counts_;  // topic -> messages at the last status line
  Time last_status_{};
};

}  // namespace mavi::sim
