#include "mavi/mapping/laser_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mavi::mapping {

void LaserOdometryParams::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("SLAM parameter out of range: ") + what);
  };
  require(submap_scans >= 2 && submap_scans <= 10000, "odometry_submap_scans (2 … 10000)");
  require(std::isfinite(insert_linear) && insert_linear >= 0, "odometry_insert_linear (>= 0 m)");
  require(std::isfinite(insert_angular) && insert_angular >= 0,
          "odometry_insert_angular (>= 0 rad)");
  require(std::isfinite(min_gain) && min_gain >= 0 && min_gain < 1, "odometry_min_gain (0 … 1)");
}

LaserOdometry::LaserOdometry(const LaserOdometryParams& params, const MatcherParams& matcher,
                             double resolution, const BeamLimits& limits)
    : params_(params),
      matcher_(matcher),
      resolution_(resolution),
      limits_(limits),
      older_(resolution),
      newer_(resolution) {
  params_.validate();
}

void LaserOdometry::insert(const ScanInput& scan) {
  insert_scan(older_, pose_, scan, limits_);
  insert_scan(newer_, pose_, scan, limits_);
  last_inserted_ = pose_;
  if (++newer_count_ >= params_.submap_scans / 2) {
    older_ = std::move(newer_);
    newer_ = TiledMap(resolution_);
    newer_count_ = 0;
  }
}

Pose2D LaserOdometry::add(const ScanInput& scan, const std::vector<ScanPoint>& points) {
  if (!started_) {
    started_ = true;
    pose_ = anchor_pose_ = scan.odom;
    last_odom_ = anchor_odom_ = scan.odom;
    last_stamp_ = scan.stamp;
    if (params_.enabled) insert(scan);
    return pose_;
  }
  const bool odometry_moved =
      scan.odom.x != last_odom_.x || scan.odom.y != last_odom_.y || scan.odom.yaw != last_odom_.yaw;
  const double dt = scan.stamp - last_stamp_;
  last_odom_ = scan.odom;
  last_stamp_ = scan.stamp;

  const Pose2D predicted = compose(anchor_pose_, between(anchor_odom_, scan.odom));
  Pose2D next = predicted;
  if (params_.enabled && points.size() >= 10) {
    // Logs whose stamps step back (Intel's) get the last step unscaled.
    const double f = dt > 0 && last_dt_ > 0 ? std::clamp(dt / last_dt_, 0.0, 3.0) : 1.0;
    const Pose2D constant_velocity =
        compose(pose_, Pose2D{f * last_step_.x, f * last_step_.y, f * last_step_.yaw});
    MatchResult match = match_scan(older_, points, predicted, matcher_);
    const MatchResult other = match_scan(older_, points, constant_velocity, matcher_);
    if (is_finite(other.pose) && (!is_finite(match.pose) || other.cost < match.cost)) match = other;
    // A refinement that went further than its basin from both guesses ran off.
    auto near = [&](const Pose2D& guess) {
      const Pose2D d = between(guess, match.pose);
      return std::hypot(d.x, d.y) <= 0.3 && std::abs(d.yaw) <= 0.25;
    };
    if (!is_finite(match.pose) || !(near(predicted) || near(constant_velocity))) {
      ++rejected_;
    } else if (match.cost < (1 - params_.min_gain) * scan_cost(older_, points, predicted)) {
      next = match.pose;
      ++corrected_;
    }
  }
  if (odometry_moved) {
    anchor_pose_ = next;
    anchor_odom_ = scan.odom;
  }
  last_step_ = between(pose_, next);
  last_dt_ = dt;
  pose_ = next;
  // Off, the local map is never matched against: it is not kept either.
  const Pose2D moved = between(last_inserted_, pose_);
  if (params_.enabled && (std::hypot(moved.x, moved.y) >= params_.insert_linear ||
                          std::abs(moved.yaw) >= params_.insert_angular))
    insert(scan);
  return pose_;
}

}  // namespace mavi::mapping
