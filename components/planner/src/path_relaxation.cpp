#include "path_relaxation.hpp"

#include <cmath>

#include "mavi/planner/path_check.hpp"
#include "motion_cost.hpp"

namespace mavi::planner::detail {

void relax_path(const PlanningMap& map, std::vector<Pose2D>& path, double weight, double spacing_m,
                unsigned max_sweeps) {
  if (path.size() < 2) return;
  std::vector<Pose2D> dense{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double d = std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    const int pieces = std::max(1, int(std::ceil(d / spacing_m)));
    for (int k = 1; k <= pieces; ++k)
      dense.push_back(k == pieces ? path[i]
                                  : interpolate(path[i - 1], path[i], double(k) / pieces));
  }
  const auto cost = [&](const Pose2D& a, const Pose2D& b) {
    return motion_cost(map, a, b, weight);
  };

  for (const double step : {0.2, 0.1, 0.05}) {
    if (weight <= 0) break;  // without the cost, sideways only lengthens
    for (unsigned sweep = 0; sweep < max_sweeps; ++sweep) {
      bool moved = false;
      for (std::size_t i = 1; i + 1 < dense.size(); ++i) {
        const Pose2D &prev = dense[i - 1], &next = dense[i + 1];
        const double dx = next.x - prev.x, dy = next.y - prev.y, d = std::hypot(dx, dy);
        if (d <= 0) continue;
        const double before = cost(prev, dense[i]) + cost(dense[i], next);
        for (const double side : {1.0, -1.0}) {
          const Pose2D c{dense[i].x - side * step * dy / d, dense[i].y + side * step * dx / d,
                         dense[i].yaw};
          if (cost(prev, c) + cost(c, next) >= before - 1e-9) continue;
          if (!map.valid(c.x, c.y, c.yaw) || !motion_valid(map, prev, c) ||
              !motion_valid(map, c, next))
            continue;
          dense[i] = c;
          moved = true;
          break;
        }
      }
      if (!moved) break;
    }
  }

  // Headings: the samplers leave them random, and the base need not turn but from the start's
  // heading to the goal's. Each inner vertex takes the heading that turns evenly along the path,
  // where that keeps both its motions valid (in a narrow doorway the planner's heading may be the
  // one that fits). Not judged by the cost: one vertex at a time, the turns to neighbours still
  // at random headings can grow, though the profile as a whole turns least.
  std::vector<double> along(dense.size(), 0);
  for (std::size_t i = 1; i < dense.size(); ++i)
    along[i] = along[i - 1] + std::hypot(dense[i].x - dense[i - 1].x, dense[i].y - dense[i - 1].y);
  const double turn = std::remainder(dense.back().yaw - dense.front().yaw, 2 * M_PI);
  for (unsigned sweep = 0; sweep < max_sweeps && along.back() > 0; ++sweep) {
    bool turned = false;
    for (std::size_t i = 1; i + 1 < dense.size(); ++i) {
      Pose2D c = dense[i];
      c.yaw = std::remainder(dense.front().yaw + turn * along[i] / along.back(), 2 * M_PI);
      if (std::abs(std::remainder(c.yaw - dense[i].yaw, 2 * M_PI)) < 1e-9) continue;
      const Pose2D &prev = dense[i - 1], &next = dense[i + 1];
      if (!map.valid(c.x, c.y, c.yaw) || !motion_valid(map, prev, c) || !motion_valid(map, c, next))
        continue;
      dense[i] = c;
      turned = true;
    }
    if (!turned) break;
  }

  std::vector<Pose2D> kept{dense.front()};
  for (std::size_t i = 1; i + 1 < dense.size(); ++i) {
    const Pose2D& a = kept.back();
    const bool redundant =
        cost(a, dense[i + 1]) <= cost(a, dense[i]) + cost(dense[i], dense[i + 1]) + 1e-9 &&
        motion_valid(map, a, dense[i + 1]);
    if (!redundant) kept.push_back(dense[i]);
  }
  kept.push_back(dense.back());
  path = std::move(kept);
}

}  // namespace mavi::planner::detail
