#pragma once
// mavi::Navigator — goes where the user clicks: plans on the map with OMPL (planner.hpp), follows
// the plan (path_follower.hpp), replans when something new blocks it.
//
// Subscribes goal_pose (geometry_msgs/PoseStamped in map), navigation/cancel (std_msgs/Bool),
// map (nav_msgs/OccupancyGrid, latched), tf (map -> odom from the mapping, odom -> base_link
// from the locomotion), tf_static (the fixed frames: the laser's mount is base_link -> the scan's
// frame, composed through them), scan and estop (the emergency stop,
// mavi/runtime/emergency_stop.hpp). Publishes plan (nav_msgs/Path,
// latched), navigation/status (std_msgs/String, latched: idle, planning, following, reached,
// cancelled, failed: <reason>) and cmd_vel/navigation (geometry_msgs/Twist) at rate_hz while it
// follows. The collision monitor (mavi::CollisionMonitor) checks every command on its way to the
// wheels.
//
// The plan's headings are replaced by ones that turn the base little and keep it clear of door
// frames (steady_headings.hpp); where the plan passes close to something the base slows, to
// tight_speed at the margin. Planning runs on a thread of its own (a plan takes up to
// time_budget_s); the control loop only reads its result. A path is blocked when three scan
// returns that the map does not explain lie in the footprint (grown by the margin) at poses of
// the path within blocked_lookahead_m ahead: the base stops, the returns are
// added to the map as obstacles for this goal, and it plans again from where it is. It also plans
// again after stuck_timeout_s without progress. After goal_timeout_s, or max_replans plans in a
// row that found nothing or got nowhere, it gives up with the reason. The footprint is the robot
// description's (urdf_file: base_link's collision box).
//
// The emergency stop (estop true) cancels the goal ("cancelled: emergency stop", and one zero on
// cmd_vel/navigation, as a cancel does) and every goal that comes while it is engaged fails
// ("failed: emergency stop engaged"). A goal is never resumed after the release: the user, who
// pressed the stop for a reason, sends a new one.
//
// Files: navigator_component.cpp (ports, parameters, goals, status), navigator_planning.cpp (the
// planning thread), navigator_following.cpp (the 100 Hz cycle: following, blocking, replanning).
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/geometry/msg_conversions.hpp"
#include "mavi/planner/path_blocking.hpp"
#include "mavi/planner/path_follower.hpp"
#include "mavi/planner/planner.hpp"
#include "mavi/planner/steady_headings.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::planner {

class NavigatorComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit NavigatorComponent(ComponentContext& context);
  ~NavigatorComponent() override;
  void on_start() override;
  void on_stop() override;

 private:
  enum class State { kIdle, kPlanning, kFollowing };
  void on_goal(const geometry_msgs::msg::PoseStamped& m);
  void cycle();
  void request_plan(const Pose2D& start);
  void plan_worker();
  void finish(const std::string& status);
  // Publishes the status when it changes; `always`: also when it is the same (the answer to a new
  // goal, which a client waits for).
  void set_status(const std::string& status, bool always = false);
  std::optional<Pose2D> robot_pose() const;
  bool path_blocked(const Pose2D& robot, std::vector<std::pair<double, double>>& hits) const;
  void publish_cmd(const Twist2D& t);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  PlanningMapParams map_params_;
  PlannerParams planner_params_;
  HeadingParams heading_params_;
  std::string planner_name_;
  double time_budget_s_, goal_timeout_s_, blocked_lookahead_m_, rate_hz_, stuck_timeout_s_,
      max_speed_, tight_speed_;
  double best_distance_ = 1e18, progress_s_ = 0;  // the least distance to the goal so far, and when
  int max_replans_;
  std::uint64_t seed_;
  PathFollower follower_;

  // Executor side.
  std::optional<mapping::OccupancyGrid> map_;  // as received
  mapping::OccupancyGrid goal_map_;            // the map plus what blocked this goal's paths
  std::optional<Pose2D> map_to_odom_, odom_to_base_;
  robot::TransformTree static_frames_;  // tf_static as received
  std::optional<Pose2D> laser_mount_;   // base_link -> laser_frame_ in the plane, when known
  std::string laser_frame_;
  std::vector<std::pair<double, double>> scan_points_;  // base_link
  double scan_time_ = -1e9;
  State state_ = State::kIdle;
  std::optional<Pose2D> goal_;
  double goal_since_s_ = 0;
  int failed_plans_ = 0, replans_ = 0, stuck_replans_ = 0;
  std::uint64_t plans_requested_ = 0;
  double last_cycle_s_ = 0;
  std::string status_;
  bool estop_ = false;  // estop: true engages, false releases; none received: released

  // Planning thread.
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable wake_;
  struct Job {
    std::shared_ptr<const PlanningMap> map;
    std::shared_ptr<const mapping::OccupancyGrid> grid;  // for a plan out of a tight spot
    PlanRequest request;
  };
  std::optional<Job> job_;
  std::optional<PlanResult> result_;
  std::vector<double> result_limits_;  // per pose of result_'s path, m/s
  std::uint64_t job_id_ = 0, result_id_ = 0;
  bool stopping_ = false;

  std::shared_ptr<Publisher<nav_msgs::msg::Path>> plan_pub_;
  std::shared_ptr<Publisher<std_msgs::msg::String>> status_pub_;
  std::shared_ptr<Publisher<geometry_msgs::msg::Twist>> cmd_pub_;
  std::vector<std::shared_ptr<void>> subscriptions_;
};

}  // namespace mavi::planner
