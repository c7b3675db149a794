#include "mavi/collision_monitor/obstacle_sensors.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mavi::collision_monitor {

ObstacleSensors::ObstacleSensors(const ObstacleSensorParams& params,
                                 const CollisionMonitorParams& footprint,
                                 std::vector<robot::PlanarMount> ultrasonic_mounts)
    : params_(params),
      footprint_(footprint),
      mounts_(std::move(ultrasonic_mounts)),
      ranges_(mounts_.size()) {}

void ObstacleSensors::add_scan(double t, const std::vector<float>& ranges, double angle_min,
                               double angle_increment, double range_min, double range_max,
                               double mount_x, double mount_y, double mount_yaw) {
  scan_points_.clear();
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double r = ranges[i];
    if (!std::isfinite(r) || r < range_min || r > range_max) continue;
    const double a = mount_yaw + angle_min + angle_increment * static_cast<double>(i);
    const double x = mount_x + r * std::cos(a), y = mount_y + r * std::sin(a);
    // A return from inside the base is the robot itself (the arm through the scan plane).
    if (footprint_distance(footprint_, 0, x, y) < -params_.self_margin) continue;
    scan_points_.push_back({x, y, "lidar"});
  }
  scan_time_ = t;
}

void ObstacleSensors::add_range(double t, std::size_t index, double range, double field_of_view,
                                double min_range) {
  if (index >= mounts_.size()) return;
  const robot::PlanarMount& mount = mounts_[index];
  Range& slot = ranges_[index];
  slot.time = t;
  slot.points.clear();
  if (std::isnan(range) || range == std::numeric_limits<double>::infinity())
    return;  // nothing in range
  const double r = std::isfinite(range) ? std::max(range, min_range)
                                        : min_range;  // −inf: closer than measurable
  // The echo may come from anywhere across the cone: its middle and both edges.
  for (double d : {-0.5, 0.0, 0.5}) {
    const double a = mount.yaw + d * field_of_view;
    slot.points.push_back(
        {mount.x + r * std::cos(a), mount.y + r * std::sin(a), mount.frame.c_str()});
  }
}

void ObstacleSensors::add_unplaced_scan(double t, const std::string& frame,
                                        const std::string& why) {
  if (!scan_time_ && !first_unplaced_time_) first_unplaced_time_ = t;
  unplaced_time_ = t;
  unplaced_frame_ = frame;  // the same text every scan: no allocation
  unplaced_why_ = why;
}

bool ObstacleSensors::lidar_lost(double now) const {
  // Timed from the newest placed scan; before any, from the first scan heard at all.
  const std::optional<double> since = scan_time_ ? scan_time_ : first_unplaced_time_;
  return since && now - *since > params_.scan_timeout_s;
}

std::string ObstacleSensors::lidar_lost_reason(double now) const {
  if (unplaced_time_ && (!scan_time_ || *unplaced_time_ > *scan_time_) &&
      now - *unplaced_time_ <= params_.scan_timeout_s)
    return "stop: scans in frame '" + unplaced_frame_ + "' cannot be placed in base_link (" +
           unplaced_why_ + "): the base is blind";
  return "stop: no scan for more than the scan timeout: the base is blind";
}

std::vector<ObstaclePoint> ObstacleSensors::points(double now) const {
  std::vector<ObstaclePoint> out;
  if (scan_time_ && now - *scan_time_ <= params_.scan_timeout_s) out = scan_points_;
  for (const Range& r : ranges_)
    if (r.time && now - *r.time <= params_.ultrasonic_timeout_s)
      out.insert(out.end(), r.points.begin(), r.points.end());
  return out;
}

MonitorResult check_command(const CollisionMonitorParams& params, const ObstacleSensors& sensors,
                            const Twist2D& command, double now) {
  if (sensors.lidar_lost(now) && (command.vx != 0 || command.vy != 0 || command.wz != 0)) {
    MonitorResult r;
    r.action = MonitorResult::Action::kStop;
    r.scale = 0;
    r.reason = sensors.lidar_lost_reason(now);
    return r;
  }
  return monitor_command(params, sensors.points(now), command);
}

CollisionMonitorParams footprint_params(const robot::Footprint& f, const std::string& urdf_file) {
  if (!(f.half_length > 0 && f.half_width > 0))
    throw std::invalid_argument(urdf_file + ": no footprint (base_link has no collision box)");
  CollisionMonitorParams m;
  m.half_length = f.half_length;
  m.half_width = f.half_width;
  return m;
}

}  // namespace mavi::collision_monitor
