#include "mavi/planner/grid_reference.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

#include "mavi/planner/path_check.hpp"

namespace mavi::planner {
namespace {

constexpr int kHeadings = 16;  // over [0, π): a rectangle looks the same turned by π

// Which cells are passable, decided lazily: A* looks at a fraction of a large map.
class Passable {
 public:
  Passable(const PlanningMap& map)
      : map_(map), state_(std::size_t(map.width()) * map.height(), kUnknown) {}

  void force(int ix, int iy) { state_[index(ix, iy)] = kYes; }

  bool operator()(int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= map_.width() || iy >= map_.height()) return false;
    std::uint8_t& s = state_[index(ix, iy)];
    if (s == kUnknown) s = decide(ix, iy) ? kYes : kNo;
    return s == kYes;
  }

 private:
  static constexpr std::uint8_t kUnknown = 0, kYes = 1, kNo = 2;
  std::size_t index(int ix, int iy) const { return std::size_t(iy) * map_.width() + ix; }
  bool decide(int ix, int iy) const {
    const double x = (ix + 0.5) * map_.resolution(), y = (iy + 0.5) * map_.resolution();
    for (int k = 0; k < kHeadings; ++k)
      if (map_.valid(x, y, M_PI * k / kHeadings)) return true;
    return false;
  }

  const PlanningMap& map_;
  std::vector<std::uint8_t> state_;
};

// Whether the segment a → b (grid frame, m) crosses passable cells only: every cell it enters,
// and both cells beside a lattice point it passes exactly (Amanatides & Woo 1987).
bool line_of_sight(const PlanningMap& map, Passable& passable, double ax, double ay, double bx,
                   double by) {
  const double res = map.resolution();
  const double x0 = ax / res, y0 = ay / res, x1 = bx / res, y1 = by / res;
  int ix = int(std::floor(x0)), iy = int(std::floor(y0));
  const int ex = int(std::floor(x1)), ey = int(std::floor(y1));
  const double dx = x1 - x0, dy = y1 - y0;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double step_x = dx != 0 ? 1 / std::abs(dx) : inf, step_y = dy != 0 ? 1 / std::abs(dy) : inf;
  double next_x = dx != 0 ? (sx > 0 ? ix + 1 - x0 : x0 - ix) * step_x : inf;
  double next_y = dy != 0 ? (sy > 0 ? iy + 1 - y0 : y0 - iy) * step_y : inf;
  for (int guard = std::abs(ex - ix) + std::abs(ey - iy) + 2; guard > 0; --guard) {
    if (!passable(ix, iy)) return false;
    if (ix == ex && iy == ey) return true;
    if (std::abs(next_x - next_y) < 1e-12) {  // through a corner: both side cells count
      if (!passable(ix + sx, iy) || !passable(ix, iy + sy)) return false;
      ix += sx, iy += sy, next_x += step_x, next_y += step_y;
    } else if (next_x < next_y) {
      ix += sx, next_x += step_x;
    } else {
      iy += sy, next_y += step_y;
    }
  }
  return passable(ex, ey);
}

}  // namespace

ReferenceResult grid_reference(const PlanningMap& map, const Pose2D& start_map,
                               const Pose2D& goal_map) {
  const auto t0 = std::chrono::steady_clock::now();
  ReferenceResult result;
  const auto finish = [&] {
    result.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  const Pose2D start = map.to_grid(start_map), goal = map.to_grid(goal_map);
  if (!map.contains(start.x, start.y) || !map.contains(goal.x, goal.y)) return finish();

  const int w = map.width(), h = map.height();
  const double res = map.resolution();
  const auto cell = [&](double v, int n) { return std::min(int(v / res), n - 1); };
  const int sx = cell(start.x, w), sy = cell(start.y, h), gx = cell(goal.x, w),
            gy = cell(goal.y, h);
  Passable passable(map);
  passable.force(sx, sy);
  passable.force(gx, gy);

  // Lazy Theta* (Nash, Koenig & Tovey, AAAI 2010; Theta*: Nash, Daniel, Koenig & Felner, AAAI
  // 2007): A* on the 8-connected grid in which a cell takes its parent's parent as its own when
  // that one sees it — checked lazily, when the cell is expanded, once per expansion instead of
  // once per neighbour. The Euclidean distance is the heuristic (consistent for any-angle moves).
  const std::size_t cells = std::size_t(w) * h;
  const auto centre = [&](std::int32_t i) {
    return std::pair<double, double>{(i % w + 0.5) * res, (i / w + 0.5) * res};
  };
  const auto distance = [&](std::int32_t a, std::int32_t b) {
    return res * std::hypot(double(a % w - b % w), double(a / w - b / w));
  };
  const auto sees = [&](std::int32_t a, std::int32_t b) {
    const auto [ax, ay] = centre(a);
    const auto [bx, by] = centre(b);
    return line_of_sight(map, passable, ax, ay, bx, by);
  };
  // The 8-connected neighbour j of i, if the step is allowed: j passable and, diagonally, both
  // cells beside the step too (no cutting a blocked corner).
  const auto step = [&](std::int32_t i, int dx, int dy, std::int32_t& j) {
    const int ix = i % w, iy = i / w, nx = ix + dx, ny = iy + dy;
    if (!passable(nx, ny)) return false;
    if (dx != 0 && dy != 0 && (!passable(ix + dx, iy) || !passable(ix, iy + dy))) return false;
    j = ny * w + nx;
    return true;
  };
  std::vector<double> g(cells, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(cells, -1);
  std::vector<std::uint8_t> closed(cells, 0);
  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const std::int32_t s = sy * w + sx, goal_index = gy * w + gx;
  g[s] = 0;
  parent[s] = s;
  open.push({distance(s, goal_index), s});
  while (!open.empty()) {
    const std::int32_t i = open.top().second;
    open.pop();
    if (closed[i]) continue;  // a stale entry
    if (parent[i] != i && !sees(parent[i], i)) {
      // The lazy assumption failed: the best closed neighbour becomes the parent (the one that
      // put i on the open list is among them, so there is one).
      g[i] = std::numeric_limits<double>::infinity();
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          std::int32_t j;
          if ((dx != 0 || dy != 0) && step(i, dx, dy, j) && closed[j] &&
              g[j] + distance(j, i) < g[i]) {
            g[i] = g[j] + distance(j, i);
            parent[i] = j;
          }
        }
    }
    closed[i] = 1;
    ++result.expanded;
    if (i == goal_index) break;
    const std::int32_t p = parent[i];
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        std::int32_t j;
        if ((dx == 0 && dy == 0) || !step(i, dx, dy, j) || closed[j]) continue;
        const double through_parent = g[p] + distance(p, j);
        if (through_parent < g[j]) {
          g[j] = through_parent;
          parent[j] = p;
          open.push({through_parent + distance(j, goal_index), j});
        }
      }
  }
  if (!closed[goal_index]) return finish();

  // The cell chain, start to goal, with the exact start and goal positions at its ends.
  std::vector<std::pair<double, double>> chain;
  for (std::int32_t i = goal_index;; i = parent[i]) {
    chain.push_back(centre(i));
    if (i == s) break;
  }
  std::reverse(chain.begin(), chain.end());
  if (chain.size() == 1) chain.push_back(chain.front());  // start and goal in one cell
  chain.front() = {start.x, start.y};
  chain.back() = {goal.x, goal.y};

  // The exact ends may see further than their cells' centres did: one more pass of shortcuts.
  std::vector<Pose2D> path{start};
  std::size_t from = 0;
  while (from + 1 < chain.size()) {
    std::size_t to = from + 1;
    while (to + 1 < chain.size() &&
           line_of_sight(map, passable, chain[from].first, chain[from].second, chain[to + 1].first,
                         chain[to + 1].second))
      ++to;
    path.push_back({chain[to].first, chain[to].second, start.yaw});
    from = to;
  }
  path.back().yaw = goal.yaw;
  for (Pose2D& p : path) p = map.to_map(p);
  result.path = std::move(path);
  result.length_m = path_length(result.path);
  result.found = true;
  return finish();
}

}  // namespace mavi::planner
