#include "mavi/planner/steady_headings.hpp"

#include <cmath>

#include "mavi/planner/path_check.hpp"

namespace mavi::planner {

std::vector<Pose2D> steady_headings(const PlanningMap& map, const std::vector<Pose2D>& path) {
  if (path.size() < 2) return path;
  auto valid = [&](const Pose2D& p) {
    const Pose2D g = map.to_grid(p);
    return map.valid(g.x, g.y, g.yaw);
  };
  auto motion_ok = [&](const Pose2D& a, const Pose2D& b) { return motion_valid(map, map.to_grid(a), map.to_grid(b)); };
  // The plan resampled every 5 cm, with its own headings.
  constexpr double kStep = 0.05;
  std::vector<Pose2D> planned{path.front()};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Pose2D& a = path[i];
    const Pose2D& b = path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / kStep)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      planned.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), wrap(a.yaw + t * wrap(b.yaw - a.yaw))});
    }
  }
  // Hold the heading; where the held one is not valid, take the plan's heading there, reached by
  // turning over the last metre at most before it (the shortest stretch, of 0, 3, 9 or 19 steps,
// whose motions are valid);
  // where no such stretch is found, the plan's headings are kept from there on.
  std::vector<Pose2D> out{planned.front()};
  for (std::size_t i = 1; i < planned.size(); ++i) {
    Pose2D held{planned[i].x, planned[i].y, out.back().yaw};
    if (valid(held) && motion_ok(out.back(), held)) {
      out.push_back(held);
      continue;
    }
    bool turned = false;
    for (std::size_t back : {0u, 3u, 9u, 19u}) {
      // The headings of the last `back` poses and of this one spread evenly from the heading
      // before them to the plan's heading here.
      if (back + 1 > out.size()) break;
      const std::size_t first = out.size() - back;  // the first pose to re-head
      const double h0 = out[first - 1].yaw, gap = wrap(planned[i].yaw - h0);
      std::vector<Pose2D> trial(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(first));
      bool ok = true;
      for (std::size_t j = 0; j <= back && ok; ++j) {
        const Pose2D& at = j < back ? out[first + j] : planned[i];
        const Pose2D p{at.x, at.y, wrap(h0 + gap * static_cast<double>(j + 1) / static_cast<double>(back + 1))};
        ok = valid(p) && motion_ok(trial.back(), p);
        trial.push_back(p);
      }
      if (ok) {
        out = std::move(trial);
        turned = true;
        break;
      }
    }
    if (!turned) {
      // The plan's own pose; should the motion to it not be valid, the check at the end keeps
      // the plan's headings throughout.
      out.push_back(planned[i]);
    }
  }
  // The turn to the goal's heading, on the spot.
  const Pose2D goal = path.back();
  const double gap = wrap(goal.yaw - out.back().yaw);
  const int turns = static_cast<int>(std::ceil(std::abs(gap) / 0.05));
  const double h = out.back().yaw;
  for (int j = 1; j <= turns; ++j) out.push_back({goal.x, goal.y, wrap(h + gap * j / turns)});
  out.back().yaw = goal.yaw;

  std::vector<Pose2D> in_grid;
  in_grid.reserve(out.size());
  for (const Pose2D& p : out) in_grid.push_back(map.to_grid(p));
  return path_valid(map, in_grid) ? out : path;
}

}  // namespace mavi::planner
