#pragma once
// Path following for the holonomic base: pure pursuit in x/y (by default with its direction
// replaced by the path's tangent plus feedback on the offset from the path, which does not cut
// corners) with the heading controlled on its
// own (Coulter, "Implementation of the pure pursuit path tracking algorithm", CMU-RI-TR-92-01,
// with the steering replaced by a velocity towards the look-ahead point, which a Mecanum base can
// drive directly). Pure: poses in, a twist in base_link out.
//
// The speed is the least of: the limit; √(2·a·d) to stop at the goal d ahead along the path;
// √(a_lat / κ) for the path's curvature κ over the look-ahead (the turn ahead); the path's own
// speed limits from here to the look-ahead point; less the further the base is off the path. Each
// axis of the twist changes by at most its acceleration × dt from the last command. The heading
// follows the plan's own heading where the base is, not the direction of travel: the planner
// checked the footprint at those headings. So the speed is also held to what lets the heading keep
// up with the path's turn, and falls to zero while the heading lags by more than 0.3 rad.
#include <cstddef>
#include <vector>

#include "mavi/geometry/pose2d.hpp"

namespace mavi::planner {

struct FollowerParams {
  double max_speed = 0.4;             // m/s
  double max_yaw_rate = 1.0;          // rad/s
  double max_acceleration = 0.5;      // m/s²
  double max_yaw_acceleration = 1.5;  // rad/s²
  double lateral_acceleration = 0.3;  // m/s², for the curvature limit
  double lookahead = 0.5;             // m
  double heading_gain = 1.5;          // 1/s
  double position_gain = 1.0;         // 1/s, the final approach to the goal
  double cross_track_gain =
      2.0;  // 1/s: velocity along the tangent plus this × the offset (0: pure pursuit)
  // Off the path by more than the first, the speed along it falls, to nothing at the second: back
  // onto the path first (only the path was checked for collisions). Only with cross_track_gain.
  double cross_track_slow = 0.02, cross_track_hold = 0.06;  // m
  double goal_tolerance_xy = 0.08;                          // m
  double goal_tolerance_yaw = 0.08;                         // rad
  void validate() const;                                    // throws std::invalid_argument
};

struct FollowerOutput {
  Twist2D command;  // base_link
  bool reached = false;
  double distance_to_goal = 0;  // m, along the path
  double cross_track = 0;       // m, from the path
};

class PathFollower {
 public:
  explicit PathFollower(const FollowerParams& params);
  // A new path (map frame, at least one pose); the last is the goal with its heading.
  // speed_limits, if given, one per pose (m/s, > 0): the most the base may drive there (slow in a
  // door, say); the speed is held to the least of them from the base to the look-ahead point.
  void set_path(std::vector<Pose2D> path, std::vector<double> speed_limits = {});
  void clear();
  bool active() const { return !path_.empty(); }
  const std::vector<Pose2D>& path() const { return path_; }
  // One control step from the robot's pose in map; dt since the last step. A pose that is not
  // finite gives a zero command.
  FollowerOutput step(const Pose2D& robot, double dt);

 private:
  Pose2D at_arc(double s) const;
  FollowerParams params_;
  std::vector<Pose2D> path_;
  std::vector<double> arc_;     // arc length at each pose
  std::vector<double> limits_;  // per pose, m/s (empty: none)
  std::size_t segment_ = 0;     // progress: the segment of the last projection
  Twist2D last_;
};

}  // namespace mavi::planner
