#include "mavi/station/path_progress.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavi::station {

std::optional<double> distance_left(const std::vector<PathPoint>& path, double x, double y) {
  if (path.empty()) return std::nullopt;
  if (path.size() == 1) return std::hypot(path[0].x - x, path[0].y - y);
  // Length from each vertex to the end, then the nearest point over all segments.
  std::vector<double> rest(path.size(), 0.0);
  for (std::size_t i = path.size() - 1; i-- > 0;)
    rest[i] = rest[i + 1] + std::hypot(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y);
  double best = std::numeric_limits<double>::infinity(), left = rest[0];
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double dx = path[i + 1].x - path[i].x, dy = path[i + 1].y - path[i].y;
    const double len2 = dx * dx + dy * dy;
    // The projection's parameter along the segment, clamped to it.
    const double s =
        len2 > 0 ? std::clamp(((x - path[i].x) * dx + (y - path[i].y) * dy) / len2, 0.0, 1.0) : 0;
    const double px = path[i].x + s * dx, py = path[i].y + s * dy;
    const double d = std::hypot(x - px, y - py);
    if (d <= best) {
      best = d;
      left = rest[i + 1] + (1 - s) * std::sqrt(len2);
    }
  }
  return left;
}

}  // namespace mavi::station
