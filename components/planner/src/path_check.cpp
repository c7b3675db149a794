#include "mavi/planner/path_check.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::planner {
namespace {

double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

}  // namespace

Pose2D interpolate(const Pose2D& a, const Pose2D& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), wrap(a.yaw + t * std::remainder(b.yaw - a.yaw, 2 * M_PI))};
}

int motion_steps(const PlanningMap& map, const Pose2D& a, const Pose2D& b) {
  const double xy = std::hypot(b.x - a.x, b.y - a.y);
  const double turn = std::abs(std::remainder(b.yaw - a.yaw, 2 * M_PI)) *
                      map.params().footprint.circumscribed_radius();
  const double n = std::ceil(std::max(xy, turn) / map.resolution());
  return n >= 1 ? int(std::min(n, 1e8)) : 1;
}

bool motion_valid(const PlanningMap& map, const Pose2D& a, const Pose2D& b, double* last_valid_t) {
  const int n = motion_steps(map, a, b);
  for (int i = 1; i <= n; ++i) {
    const double t = double(i) / n;
    const Pose2D p = interpolate(a, b, t);
    if (!map.valid(p.x, p.y, p.yaw)) {
      if (last_valid_t) *last_valid_t = double(i - 1) / n;
      return false;
    }
  }
  return true;
}

bool path_valid(const PlanningMap& map, const std::vector<Pose2D>& path) {
  if (path.empty() || !map.valid(path[0].x, path[0].y, path[0].yaw)) return false;
  for (std::size_t i = 1; i < path.size(); ++i)
    if (!motion_valid(map, path[i - 1], path[i])) return false;
  return true;
}

double path_length(const std::vector<Pose2D>& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return length;
}

}  // namespace mavi::planner
