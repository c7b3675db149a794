#include "mavi/planner/obstacle_sensors.hpp"

#include <cmath>
#include <limits>

namespace mavi::planner {
namespace {
const char* const kUltrasonicNames[12] = {"ultrasonic_0", "ultrasonic_1",  "ultrasonic_2",
                                          "ultrasonic_3", "ultrasonic_4",  "ultrasonic_5",
                                          "ultrasonic_6", "ultrasonic_7",  "ultrasonic_8",
                                          "ultrasonic_9", "ultrasonic_10", "ultrasonic_11"};
}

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

void ObstacleSensors::add_range(double t, int index, double range, double field_of_view,
                                double min_range) {
  if (index < 0 || index >= 12) return;
  Range& slot = ranges_[static_cast<std::size_t>(index)];
  slot.time = t;
  slot.points.clear();
  if (std::isnan(range) || range == std::numeric_limits<double>::infinity())
    return;  // nothing in range
  const double r = std::isfinite(range) ? std::max(range, min_range)
                                        : min_range;  // −inf: closer than measurable
  const double heading = index * M_PI / 6;
  const double mx = params_.ultrasonic_mount_radius * std::cos(heading),
               my = params_.ultrasonic_mount_radius * std::sin(heading);
  // The echo may come from anywhere across the cone: its middle and both edges.
  for (double d : {-0.5, 0.0, 0.5}) {
    const double a = heading + d * field_of_view;
    slot.points.push_back({mx + r * std::cos(a), my + r * std::sin(a), kUltrasonicNames[index]});
  }
}

std::vector<ObstaclePoint> ObstacleSensors::points(double now) const {
  std::vector<ObstaclePoint> out;
  if (scan_time_ && now - *scan_time_ <= params_.scan_timeout_s) out = scan_points_;
  for (const Range& r : ranges_)
    if (r.time && now - *r.time <= params_.ultrasonic_timeout_s)
      out.insert(out.end(), r.points.begin(), r.points.end());
  return out;
}

}  // namespace mavi::planner
