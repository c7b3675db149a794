#include "mavi/planner/path_check.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::planner {
namespace {

// sqrt(x² + y²): std::hypot's care against overflow is not needed for metres on a map, and it
// is several times slower in glibc; these are the hot paths.
double norm(double x, double y) { return std::sqrt(x * x + y * y); }

}  // namespace

Pose2D interpolate(const Pose2D& a, const Pose2D& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
          wrap_angle(a.yaw + t * std::remainder(b.yaw - a.yaw, 2 * M_PI))};
}

int motion_steps(const PlanningMap& map, const Pose2D& a, const Pose2D& b) {
  const double xy = norm(b.x - a.x, b.y - a.y);
  const double turn = std::abs(std::remainder(b.yaw - a.yaw, 2 * M_PI)) *
                      map.params().footprint.circumscribed_radius();
  const double n = std::ceil((xy + turn) / map.resolution());
  return n >= 1 ? int(std::min(n, 1e8)) : 1;
}

bool motion_valid(const PlanningMap& map, const Pose2D& a, const Pose2D& b, double* last_valid_t) {
  const int n = motion_steps(map, a, b);
  const double step_xy = norm(b.x - a.x, b.y - a.y) / n;  // between consecutive poses
  int last_valid = 0;
  for (int i = 1; i <= n;) {
    const Pose2D p = interpolate(a, b, double(i) / n);
    const double free = map.free_radius(p.x, p.y);
    if (free >= 0) {
      // Poses i … i + k lie within `free` of this one (at any heading): valid.
      if (step_xy <= 0) return true;  // a turn on the spot, all of it inside the disc
      const int k = int(std::min(free / step_xy, double(n)));
      last_valid = std::min(n, i + k);
      i = last_valid + 1;
      continue;
    }
    if (!map.valid(p.x, p.y, p.yaw)) {
      if (last_valid_t) *last_valid_t = double(last_valid) / n;
      return false;
    }
    last_valid = i++;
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
