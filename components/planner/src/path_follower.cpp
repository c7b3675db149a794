#include "mavi/planner/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mavi::planner {
namespace {

double toward(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

}  // namespace

void FollowerParams::validate() const {
  for (double v :
       {max_speed, max_yaw_rate, max_acceleration, max_yaw_acceleration, lateral_acceleration,
        lookahead, heading_gain, position_gain, goal_tolerance_xy, goal_tolerance_yaw})
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument("path follower: every limit, gain and tolerance must be > 0");
  if (!std::isfinite(cross_track_gain) || cross_track_gain < 0)
    throw std::invalid_argument("path follower: cross_track_gain must be >= 0");
  if (!(cross_track_slow >= 0) || !(cross_track_hold > cross_track_slow) ||
      !std::isfinite(cross_track_hold))
    throw std::invalid_argument("path follower: want 0 <= cross_track_slow < cross_track_hold");
}

PathFollower::PathFollower(const FollowerParams& params) : params_(params) { params_.validate(); }

void PathFollower::set_path(std::vector<Pose2D> path, std::vector<double> speed_limits) {
  for (const Pose2D& p : path)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
      throw std::invalid_argument("path follower: a path pose is not finite");
  if (!speed_limits.empty() && speed_limits.size() != path.size())
    throw std::invalid_argument("path follower: " + std::to_string(speed_limits.size()) +
                                " speed limits for " + std::to_string(path.size()) + " poses");
  for (double v : speed_limits)
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument("path follower: a speed limit must be finite and > 0");
  path_ = std::move(path);
  limits_ = std::move(speed_limits);
  arc_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    arc_[i] = arc_[i - 1] + std::hypot(path_[i].x - path_[i - 1].x, path_[i].y - path_[i - 1].y);
  segment_ = 0;
}

void PathFollower::clear() {
  path_.clear();
  limits_.clear();
  arc_.clear();
  segment_ = 0;
  last_ = {};
}

Pose2D PathFollower::at_arc(double s) const {
  if (s <= 0) return path_.front();
  if (s >= arc_.back()) return path_.back();
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()) - 1;
  const double len = arc_[i + 1] - arc_[i], f = len > 0 ? (s - arc_[i]) / len : 0;
  return {path_[i].x + f * (path_[i + 1].x - path_[i].x),
          path_[i].y + f * (path_[i + 1].y - path_[i].y),
          path_[i].yaw + f * wrap_angle(path_[i + 1].yaw - path_[i].yaw)};
}

FollowerOutput PathFollower::step(const Pose2D& robot, double dt) {
  FollowerOutput out;
  if (path_.empty() || !std::isfinite(robot.x) || !std::isfinite(robot.y) ||
      !std::isfinite(robot.yaw) || !(dt > 0)) {
    last_ = {};
    return out;
  }
  dt = std::min(dt, 0.2);
  // Project onto the path, searching forward from the last segment (a path may pass the same
  // place twice: progress only moves on), a few metres at most.
  double best = 1e18, s_robot = arc_[segment_];
  for (std::size_t i = segment_; i + 1 < path_.size() && arc_[i] <= arc_[segment_] + 3.0; ++i) {
    const double ax = path_[i].x, ay = path_[i].y, bx = path_[i + 1].x - ax,
                 by = path_[i + 1].y - ay;
    const double len2 = bx * bx + by * by;
    const double f =
        len2 > 0 ? std::clamp(((robot.x - ax) * bx + (robot.y - ay) * by) / len2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(robot.x - ax - f * bx, robot.y - ay - f * by);
    if (d < best) best = d, segment_ = i, s_robot = arc_[i] + f * std::sqrt(len2);
  }
  if (path_.size() == 1) best = std::hypot(robot.x - path_[0].x, robot.y - path_[0].y);
  out.cross_track = best;
  const Pose2D& goal = path_.back();
  const double to_goal_straight = std::hypot(goal.x - robot.x, goal.y - robot.y);
  out.distance_to_goal = std::max(arc_.back() - s_robot, to_goal_straight);
  const double yaw_error_goal = wrap_angle(goal.yaw - robot.yaw);
  if (to_goal_straight < params_.goal_tolerance_xy &&
      std::abs(yaw_error_goal) < params_.goal_tolerance_yaw) {
    out.reached = true;
    last_ = {};
    return out;
  }

  // The look-ahead point, and the path's turn between here and there.
  const Pose2D target = at_arc(s_robot + params_.lookahead);
  const Pose2D here = at_arc(s_robot);
  const double turn = std::abs(
      wrap_angle(std::atan2(target.y - here.y, target.x - here.x) -
                 std::atan2(at_arc(s_robot + 0.1).y - here.y, at_arc(s_robot + 0.1).x - here.x)));
  const double curvature = 2 * std::sin(turn) / params_.lookahead;  // the arc through both points
  double speed = params_.max_speed;
  speed = std::min(speed, std::sqrt(2 * params_.max_acceleration * out.distance_to_goal));
  if (curvature > 1e-6)
    speed = std::min(speed, std::sqrt(params_.lateral_acceleration / curvature));
  if (!limits_.empty())
    for (std::size_t i = segment_; i < path_.size() && arc_[i] <= s_robot + params_.lookahead; ++i)
      speed = std::min(speed, limits_[i]);
  double dx = target.x - robot.x, dy = target.y - robot.y;
  if (to_goal_straight < params_.lookahead)
    dx = goal.x - robot.x, dy = goal.y - robot.y;  // home in on the goal
  const double norm = std::hypot(dx, dy);
  // Within the tolerance only the heading is left to settle.
  if (to_goal_straight < params_.goal_tolerance_xy * 0.5 || norm < 1e-9)
    speed = 0;
  else
    speed = std::min(
        speed, params_.position_gain * to_goal_straight + 0.02);  // + 2 cm/s: no endless creep
  // The heading the plan has where the base is (a step ahead, for the lag): the plan was checked
  // for collision at its own headings, and a corner swung early through a door would not be.
  // At the goal's position, the goal's heading whatever the projection says: a path that ends
  // with a hook (or a turn on the spot) can leave the base's projection short of the end, with a
  // heading ahead that is not the goal's, and no speed left to get further.
  const double yaw_target =
      to_goal_straight < params_.goal_tolerance_xy ? goal.yaw : at_arc(s_robot + 0.1).yaw;
  const double yaw_error = wrap_angle(yaw_target - robot.yaw);
  // The heading must keep up: no faster than half the yaw rate limit allows for the turn the path
  // makes over the look-ahead, and slower still while the heading lags (on the spot beyond 0.3
  // rad).
  const double path_turn = std::abs(wrap_angle(target.yaw - here.yaw));
  if (path_turn > 1e-6)
    speed = std::min(speed, 0.5 * params_.max_yaw_rate * params_.lookahead / path_turn);
  speed *= std::clamp(1.0 - (std::abs(yaw_error) - 0.1) / 0.2, 0.0, 1.0);
  double vx_map = norm > 1e-9 ? speed * dx / norm : 0, vy_map = norm > 1e-9 ? speed * dy / norm : 0;
  if (params_.cross_track_gain > 0 && to_goal_straight >= params_.lookahead && speed > 0) {
    // Along the path's tangent, with the offset from the path fed back: the pursuit of a point
    // ahead alone cuts corners by a good part of the look-ahead, which at a door frame is more
    // than the margin.
    const Pose2D ahead = at_arc(s_robot + 0.1);
    const double tx = ahead.x - here.x, ty = ahead.y - here.y, tn = std::hypot(tx, ty);
    if (tn > 1e-9) {
      const double along =
          speed * std::clamp(1 - (out.cross_track - params_.cross_track_slow) /
                                     (params_.cross_track_hold - params_.cross_track_slow),
                             0.0, 1.0);
      vx_map = along * tx / tn + params_.cross_track_gain * (here.x - robot.x);
      vy_map = along * ty / tn + params_.cross_track_gain * (here.y - robot.y);
      const double v = std::hypot(vx_map, vy_map),
                   cap = std::max(speed, params_.cross_track_gain * out.cross_track);
      if (v > cap) vx_map *= cap / v, vy_map *= cap / v;
    }
  }
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  const double wz =
      std::clamp(params_.heading_gain * yaw_error, -params_.max_yaw_rate, params_.max_yaw_rate);
  const Twist2D wanted{c * vx_map + s * vy_map, -s * vx_map + c * vy_map, wz};
  last_ = {toward(last_.vx, wanted.vx, params_.max_acceleration * dt),
           toward(last_.vy, wanted.vy, params_.max_acceleration * dt),
           toward(last_.wz, wanted.wz, params_.max_yaw_acceleration * dt)};
  out.command = last_;
  return out;
}

}  // namespace mavi::planner
