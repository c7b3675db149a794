#include "mavi/planner/steady_headings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavi/planner/path_check.hpp"

namespace mavi::planner {
namespace {

constexpr int kHeadings = 72;  // 5° apart
constexpr double kBin = 2 * M_PI / kHeadings;
constexpr double kStep = 0.05;  // m between the resampled poses
constexpr double kInfinite = std::numeric_limits<double>::infinity();

double heading(int k) { return wrap_angle(-M_PI + k * kBin); }
int ring(int k) { return (k % kHeadings + kHeadings) % kHeadings; }

// The cost of a gap g between the footprint and the nearest obstacle: (g_pref − g) / (g − m + 1 cm)
// below g_pref, 0 beyond — a barrier that grows without bound towards the margin m, so that the
// headings trade a lot of turning for a few centimetres in a door, and nothing in open space.
double gap_cost(double g, double m, double g_pref) {
  if (g >= g_pref) return 0;
  return (g_pref - g) / std::max(g - m + 0.01, 0.001);
}

}  // namespace

double footprint_clearance(const PlanningMap& map, const Pose2D& g) {
  const Footprint& f = map.params().footprint;
  const double hl = f.length_m / 2, hw = f.width_m / 2, c = std::cos(g.yaw), s = std::sin(g.yaw);
  const int nl = std::max(1, static_cast<int>(std::ceil(f.length_m / 0.06)));
  const int nw = std::max(1, static_cast<int>(std::ceil(f.width_m / 0.06)));
  double least = kInfinite;
  auto at = [&](double bx, double by) {
    least = std::min(least, map.clearance(g.x + c * bx - s * by, g.y + s * bx + c * by));
  };
  for (int i = 0; i <= nl; ++i) {
    const double bx = -hl + f.length_m * i / nl;
    at(bx, -hw);
    at(bx, hw);
  }
  for (int j = 1; j < nw; ++j) {
    const double by = -hw + f.width_m * j / nw;
    at(-hl, by);
    at(hl, by);
  }
  return least;
}

std::vector<Pose2D> steady_headings(const PlanningMap& map, const std::vector<Pose2D>& path,
                                    const HeadingParams& params) {
  if (path.size() < 2) return path;
  // The plan's positions every 5 cm (at most; the plan's own vertices kept).
  std::vector<Pose2D> at{path.front()};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Pose2D& a = path[i];
    const Pose2D& b = path[i + 1];
    const int n = static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / kStep));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      at.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), 0});
    }
  }
  const std::size_t n = at.size();
  const double g_pref = map.params().preferred_gap_m, margin = map.params().footprint.margin_m;
  auto grid = [&](std::size_t i, double yaw) { return map.to_grid({at[i].x, at[i].y, yaw}); };
  // Per pose and heading: what it costs to be there (infinite where the pose is not valid).
  std::vector<double> stay(n * kHeadings, 0.0);
  std::vector<char> open(n, 0);  // every heading valid and without cost: no motion checks needed
  for (std::size_t i = 1; i < n; ++i) {
    const Pose2D g0 = grid(i, 0);
    if (map.free_radius(g0.x, g0.y) >= g_pref) {
      open[i] = 1;
      continue;
    }
    const double ds = std::hypot(at[i].x - at[i - 1].x, at[i].y - at[i - 1].y);
    for (int k = 0; k < kHeadings; ++k) {
      const Pose2D g = grid(i, heading(k));
      double& c = stay[i * kHeadings + k];
      if (!map.valid(g.x, g.y, g.yaw)) {
        c = kInfinite;
        continue;
      }
      const double gap = footprint_clearance(map, g);
      c = params.clearance_weight * gap_cost(gap, margin, g_pref) * ds;
    }
  }
  // Forward: best[i][k], the least cost of reaching pose i at heading k; from[i][k] the heading
  // before. Pose 0 is the base itself, at its own heading; pose 1 takes the headings within a
  // step of it.
  std::vector<double> best(n * kHeadings, kInfinite);
  std::vector<int> from(n * kHeadings, -1);
  const double yaw0 = path.front().yaw;
  for (int k = 0; k < kHeadings && n > 1; ++k) {
    const double turn = std::abs(wrap_angle(heading(k) - yaw0));
    if (turn > kBin + 1e-9 || !std::isfinite(stay[kHeadings + k])) continue;
    if (!motion_valid(map, map.to_grid(path.front()), grid(1, heading(k)))) continue;
    best[kHeadings + k] = params.turn_weight * turn + stay[kHeadings + k];
  }
  for (std::size_t i = 2; i < n; ++i)
    for (int k = 0; k < kHeadings; ++k) {
      const double c = stay[i * kHeadings + k];
      if (!std::isfinite(c)) continue;
      for (int d = -1; d <= 1; ++d) {
        const int j = ring(k + d);
        const double before = best[(i - 1) * kHeadings + j];
        // (A turn on the way costs 1 % more than at the goal: equal plans hold the heading.)
        const double total = before + 1.01 * params.turn_weight * std::abs(d) * kBin + c;
        if (!(total < best[i * kHeadings + k])) continue;
        if (!(open[i] && open[i - 1]) &&
            !motion_valid(map, grid(i - 1, heading(j)), grid(i, heading(k))))
          continue;
        best[i * kHeadings + k] = total;
        from[i * kHeadings + k] = j;
      }
    }
  // The end: the spot turn from the last heading to the goal's, the short way, every heading it
  // sweeps valid there.
  const Pose2D goal = path.back();
  int last = -1;
  double least = kInfinite;
  for (int k = 0; k < kHeadings; ++k) {
    const double reached = best[(n - 1) * kHeadings + k];
    if (!std::isfinite(reached)) continue;
    const double gap = wrap_angle(goal.yaw - heading(k));
    const Pose2D spot_from = grid(n - 1, heading(k)), spot_to = map.to_grid(goal);
    const double total = reached + params.turn_weight * std::abs(gap);
    if (total < least && (std::abs(gap) < 1e-9 || motion_valid(map, spot_from, spot_to)))
      least = total, last = k;
  }
  if (last < 0) return path;
  std::vector<Pose2D> out(n);
  for (std::size_t i = n - 1, k = static_cast<std::size_t>(last); i >= 1; --i) {
    out[i] = {at[i].x, at[i].y, heading(static_cast<int>(k))};
    if (i > 1) k = static_cast<std::size_t>(from[i * kHeadings + k]);
  }
  out[0] = path.front();
  // The spot turn at the goal, 0.05 rad at a time.
  const double gap = wrap_angle(goal.yaw - out.back().yaw), h = out.back().yaw;
  const int turns = static_cast<int>(std::ceil(std::abs(gap) / 0.05));
  for (int j = 1; j <= turns; ++j) out.push_back({goal.x, goal.y, wrap_angle(h + gap * j / turns)});
  out.back() = goal;

  std::vector<Pose2D> in_grid;
  in_grid.reserve(out.size());
  for (const Pose2D& p : out) in_grid.push_back(map.to_grid(p));
  return path_valid(map, in_grid) ? out : path;
}

}  // namespace mavi::planner
