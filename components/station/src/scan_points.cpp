#include "mavi/station/scan_points.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::station {

std::vector<double> scan_points_in_map(const std::vector<float>& ranges, double angle_min,
                                       double angle_increment, double range_min, double range_max,
                                       const Pose2D& laser_in_base, const Pose2D& base_in_map,
                                       std::size_t max_points) {
  const auto valid = [&](double r) { return std::isfinite(r) && r >= range_min && r <= range_max; };
  std::size_t count = 0;
  for (const float r : ranges) count += valid(r);
  const std::size_t step = max_points > 0 ? (count + max_points - 1) / max_points : 1;
  // The laser's pose in map: base_in_map ∘ laser_in_base.
  const double c = std::cos(base_in_map.yaw), s = std::sin(base_in_map.yaw);
  const double lx = base_in_map.x + c * laser_in_base.x - s * laser_in_base.y;
  const double ly = base_in_map.y + s * laser_in_base.x + c * laser_in_base.y;
  const double lyaw = base_in_map.yaw + laser_in_base.yaw;
  const auto cm = [](double v) { return std::round(v * 100) / 100; };
  std::vector<double> out;
  std::size_t seen = 0;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double r = ranges[i];
    if (!valid(r)) continue;
    if (seen++ % std::max<std::size_t>(step, 1) != 0) continue;
    const double a = lyaw + angle_min + angle_increment * static_cast<double>(i);
    out.push_back(cm(lx + r * std::cos(a)));
    out.push_back(cm(ly + r * std::sin(a)));
  }
  return out;
}

}  // namespace mavi::station
