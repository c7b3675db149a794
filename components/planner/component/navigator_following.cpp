// mavi::Navigator: the cycle that follows the plan, sees it blocked and plans again
// (navigator_component.hpp).
#include "navigator_component.hpp"

namespace mavi::planner {
namespace {

// Scan returns on the path ahead that make it blocked.
constexpr std::size_t kBlockingReturns = 3;

}  // namespace

bool NavigatorComponent::path_blocked(const Pose2D& robot,
                                      std::vector<std::pair<double, double>>& hits) const {
  if (now_s() - scan_time_ > 0.5 || !follower_.active()) return false;
  PathBlockingParams p;
  p.lookahead_m = blocked_lookahead_m_;
  p.half_length = map_params_.footprint.length_m / 2 + map_params_.footprint.margin_m;
  p.half_width = map_params_.footprint.width_m / 2 + map_params_.footprint.margin_m;
  hits = returns_blocking_path(p, follower_.path(), robot, scan_points_, goal_map_);
  // One return alone is noise more often than an obstacle (a grazing beam at a door frame, a
  // mixed pixel): it takes three. The lidar's 1.8° steps put three on something 0.1 m wide from
  // 1.5 m, on a 5 cm chair leg from 0.8 m (nearer, the collision monitor has it anyway).
  return hits.size() >= kBlockingReturns;
}

void NavigatorComponent::cycle() {
  const double now = now_s(), dt = std::clamp(now - last_cycle_s_, 1e-3, 0.2);
  last_cycle_s_ = now;
  if (state_ == State::kIdle) return;
  if (now - goal_since_s_ > goal_timeout_s_) {
    finish("failed: timeout after " + std::to_string(static_cast<int>(goal_timeout_s_)) + " s");
    return;
  }
  const auto pose = robot_pose();
  if (state_ == State::kPlanning) {
    std::optional<PlanResult> r;
    std::vector<double> limits;
    {
      std::lock_guard lock(mutex_);
      if (result_ && result_id_ == job_id_)
        r = std::move(result_), result_.reset(), limits = std::move(result_limits_);
    }
    if (!r) return;
    if (r->status != PlanStatus::kOk) {
      // The start or the path may clear (a person walking away): try again, up to max_replans.
      if (++failed_plans_ >= max_replans_ || r->status == PlanStatus::kInvalidInput ||
          r->status == PlanStatus::kGoalInCollision) {
        finish(std::string("failed: ") + to_string(r->status) + ": " + r->message);
      } else if (pose) {
        request_plan(*pose);
      }
      return;
    }
    failed_plans_ = 0;
    auto path = std::make_unique<nav_msgs::msg::Path>();
    stamp(path->header(), context().now(), "map");
    for (const Pose2D& p : r->path) {
      geometry_msgs::msg::PoseStamped ps;
      ps.header(path->header());
      ps.pose().position().x(p.x);
      ps.pose().position().y(p.y);
      ps.pose().orientation().w(std::cos(p.yaw / 2));
      ps.pose().orientation().z(std::sin(p.yaw / 2));
      path->poses().push_back(ps);
    }
    plan_pub_->publish(std::move(path));
    log().info("plan: " + std::to_string(r->length_m) + " m in " + std::to_string(r->planning_ms) +
               " ms");
    follower_.set_path(r->path, std::move(limits));
    best_distance_ = 1e18;
    progress_s_ = now;
    state_ = State::kFollowing;
    set_status("following");
    return;
  }
  // Following.
  if (!pose) {
    publish_cmd({});
    return;
  }
  std::vector<std::pair<double, double>> hits;
  if (path_blocked(*pose, hits)) {
    // Something new is on the path: stop, put it in this goal's map (a cell per return), plan
    // again.
    for (const auto& [x, y] : hits) {
      const double gx = x - goal_map_.origin_x,
                   gy = y - goal_map_.origin_y;  // origin_yaw 0 (map_server)
      const int ix = static_cast<int>(std::floor(gx / goal_map_.resolution)),
                iy = static_cast<int>(std::floor(gy / goal_map_.resolution));
      if (ix >= 0 && iy >= 0 && ix < goal_map_.width && iy < goal_map_.height)
        goal_map_.data[static_cast<std::size_t>(iy) * goal_map_.width + ix] = 100;
    }
    ++replans_;
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const auto& [x, y] : hits)
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    log().info(str("path blocked by ", hits.size(), " scan returns in [", x0, ", ", y0, "] .. [",
                   x1, ", ", y1, "]: replanning"));
    request_plan(*pose);
    return;
  }
  const FollowerOutput out = follower_.step(*pose, dt);
  if (out.reached) {
    finish("reached");
    return;
  }
  if (out.distance_to_goal < best_distance_ - 0.05)
    best_distance_ = out.distance_to_goal, progress_s_ = now;
  if (now - progress_s_ > stuck_timeout_s_) {
    // Held (by the collision monitor, by something the scan shows but the path check does not
    // count): another plan from here, which counts against max_replans.
    if (++stuck_replans_ >= max_replans_) {
      finish("failed: no progress for " + std::to_string(static_cast<int>(stuck_timeout_s_)) +
             " s, " + std::to_string(stuck_replans_) + " times");
      return;
    }
    ++replans_;
    log().info("no progress for " + std::to_string(stuck_timeout_s_) + " s: replanning");
    request_plan(*pose);
    return;
  }
  publish_cmd(out.command);
}

}  // namespace mavi::planner
