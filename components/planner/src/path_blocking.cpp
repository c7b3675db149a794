#include "mavi/planner/path_blocking.hpp"

#include <cmath>
#include <cstdlib>

namespace mavi::planner {
namespace {

// Whether (x, y) in map is within two cells of an obstacle of `map`, or off it.
bool near_known_obstacle(const mapping::OccupancyGrid& map, double x, double y) {
  const int ix = static_cast<int>(std::floor((x - map.origin_x) / map.resolution));
  const int iy = static_cast<int>(std::floor((y - map.origin_y) / map.resolution));
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int cx = ix + dx, cy = iy + dy;
      if (cx < 0 || cy < 0 || cx >= map.width || cy >= map.height) return true;
      if (map.at(cx, cy) >= 50) return true;
    }
  return false;
}

}  // namespace

std::vector<std::pair<double, double>> returns_blocking_path(
    const PathBlockingParams& params, const std::vector<Pose2D>& path, const Pose2D& robot,
    const std::vector<std::pair<double, double>>& returns_base_link,
    const mapping::OccupancyGrid& map) {
  std::vector<Pose2D> ahead;
  double s = 0, nearest = 1e18;
  std::size_t start = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d = std::hypot(path[i].x - robot.x, path[i].y - robot.y);
    if (d < nearest) nearest = d, start = i;
  }
  for (std::size_t i = start; i + 1 < path.size() && s < params.lookahead_m; ++i) {
    const double len = std::hypot(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y);
    for (double f = 0; f < len; f += 0.1)
      ahead.push_back(
          {path[i].x + f / len * (path[i + 1].x - path[i].x),
           path[i].y + f / len * (path[i + 1].y - path[i].y),
           path[i].yaw + f / len * std::remainder(path[i + 1].yaw - path[i].yaw, 2 * M_PI)});
    s += len;
  }
  const double cr = std::cos(robot.yaw), sr = std::sin(robot.yaw);
  std::vector<std::pair<double, double>> hits;
  for (const auto& [bx, by] : returns_base_link) {
    const double x = robot.x + cr * bx - sr * by, y = robot.y + sr * bx + cr * by;
    if (near_known_obstacle(map, x, y)) continue;
    for (const Pose2D& p : ahead) {
      const double dx = x - p.x, dy = y - p.y, c = std::cos(p.yaw), sn = std::sin(p.yaw);
      if (std::abs(c * dx + sn * dy) <= params.half_length &&
          std::abs(-sn * dx + c * dy) <= params.half_width) {
        hits.emplace_back(x, y);
        break;
      }
    }
  }
  return hits;
}

}  // namespace mavi::planner
