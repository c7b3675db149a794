#include "mavi/mapping/laser_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavi::mapping {

std::vector<ScanPoint> scan_points(const ScanInput& scan, const BeamLimits& limits, int max_points,
                                   double range_offset) {
  std::vector<ScanPoint> points;
  const std::size_t limit = static_cast<std::size_t>(std::max(max_points, 1));
  const std::size_t stride = std::max<std::size_t>(1, (scan.ranges.size() + limit - 1) / limit);
  points.reserve(scan.ranges.size() / stride + 1);
  for (std::size_t i = 0; i < scan.ranges.size(); i += stride) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r <= limits.min_range || r >= scan.max_range ||
        r > limits.usable_range)
      continue;
    const double a = scan.angle_min + scan.angle_increment * static_cast<double>(i);
    const double matched = r + range_offset;
    const Pose2D end =
        compose(scan.laser_offset, Pose2D{matched * std::cos(a), matched * std::sin(a), 0});
    points.push_back({end.x, end.y});
  }
  return points;
}

void insert_scan(TiledMap& map, const Pose2D& pose, const ScanInput& scan,
                 const BeamLimits& limits) {
  const Pose2D laser = compose(pose, scan.laser_offset);
  const double c = std::cos(laser.yaw), s = std::sin(laser.yaw);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    double r = scan.ranges[i];
    bool hit = true;
    // No return: +inf (REP 117: nothing within range_max, as our lidar driver reports it) or a
    // reading at the range limit (CARMEN logs). It clears, if asked, only as far as the sensor
    // vouches for: its range limit, or the usable range when shorter.
    if (r == std::numeric_limits<double>::infinity() || (std::isfinite(r) && r >= scan.max_range)) {
      if (!limits.clear_on_no_return || !std::isfinite(scan.max_range)) continue;
      r = std::min(limits.usable_range, scan.max_range), hit = false;
    } else if (!std::isfinite(r) || r <= limits.min_range) {
      continue;
    } else if (r > limits.usable_range) {
      r = limits.usable_range, hit = false;
    }
    const double a = scan.angle_min + scan.angle_increment * static_cast<double>(i);
    const double lx = r * std::cos(a), ly = r * std::sin(a);
    map.add_beam(laser.x, laser.y, laser.x + c * lx - s * ly, laser.y + s * lx + c * ly, hit);
  }
  map.finish_update();
}

}  // namespace mavi::mapping
