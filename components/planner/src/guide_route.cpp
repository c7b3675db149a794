#include "mavi/planner/guide_route.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

namespace mavi::planner {

GuideRoute::GuideRoute(std::vector<std::pair<double, double>> points) : points_(std::move(points)) {
  cumulative_.reserve(points_.size());
  double s = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0)
      s += std::hypot(points_[i].first - points_[i - 1].first,
                      points_[i].second - points_[i - 1].second);
    cumulative_.push_back(s);
  }
}

std::pair<double, double> GuideRoute::at(double s) const {
  if (points_.empty()) return {0, 0};
  if (s <= 0 || points_.size() == 1) return points_.front();
  if (s >= length()) return points_.back();
  const std::size_t i = std::size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), s) -
                                    cumulative_.begin());
  const double span = cumulative_[i] - cumulative_[i - 1];
  const double t = span > 0 ? (s - cumulative_[i - 1]) / span : 0;
  return {points_[i - 1].first + t * (points_[i].first - points_[i - 1].first),
          points_[i - 1].second + t * (points_[i].second - points_[i - 1].second)};
}

GuideRoute guide_route(const PlanningMap& map, double start_x, double start_y, double goal_x,
                       double goal_y, double block_m) {
  if (!map.contains(start_x, start_y) || !map.contains(goal_x, goal_y) || !(block_m > 0)) return {};
  const double res = map.resolution();
  const int k = std::max(1, int(std::lround(block_m / res)));
  const int bw = (map.width() + k - 1) / k, bh = (map.height() + k - 1) / k;
  const double block = k * res;

  std::vector<std::uint8_t> passable(std::size_t(bw) * bh, 0);
  for (int iy = 0; iy < map.height(); ++iy)
    for (int ix = 0; ix < map.width(); ++ix)
      if (map.possibly_free(ix, iy)) passable[std::size_t(iy / k) * bw + ix / k] = 1;
  const auto free_cell = [&](int ix, int iy) {
    return ix >= 0 && iy >= 0 && ix < map.width() && iy < map.height() && map.possibly_free(ix, iy);
  };
  // Whether a possibly-free cell of block (bx, by) touches one of block (bx + dx, by + dy): along
  // the shared side (either neighbour of each cell on it), or at the shared corner.
  const auto joined = [&](int bx, int by, int dx, int dy) {
    if (dx != 0 && dy != 0) {
      const int x = dx > 0 ? (bx + 1) * k - 1 : bx * k, y = dy > 0 ? (by + 1) * k - 1 : by * k;
      return free_cell(x, y) && free_cell(x + dx, y + dy);
    }
    for (int i = 0; i < k; ++i) {
      const int x = dx > 0 ? (bx + 1) * k - 1 : dx < 0 ? bx * k : bx * k + i;
      const int y = dy > 0 ? (by + 1) * k - 1 : dy < 0 ? by * k : by * k + i;
      if (!free_cell(x, y)) continue;
      for (int j = -1; j <= 1; ++j)
        if (free_cell(x + dx + (dx == 0 ? j : 0), y + dy + (dy == 0 ? j : 0))) return true;
    }
    return false;
  };
  const auto block_of = [&](double x, double y) {
    return std::min(int(y / block), bh - 1) * bw + std::min(int(x / block), bw - 1);
  };
  const int s = block_of(start_x, start_y), g = block_of(goal_x, goal_y);
  passable[s] = passable[g] = 1;
  const auto open_at = [&](int bx, int by) {
    return bx >= 0 && by >= 0 && bx < bw && by < bh && passable[by * bw + bx];
  };

  const int gx = g % bw, gy = g / bw;
  const auto octile = [&](int bx, int by) {
    const int dx = std::abs(bx - gx), dy = std::abs(by - gy);
    return std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy);
  };
  std::vector<double> cost(passable.size(), std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(passable.size(), -1);
  std::vector<std::uint8_t> closed(passable.size(), 0);
  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[s] = 0;
  open.push({octile(s % bw, s / bw), s});
  while (!open.empty()) {
    const std::int32_t i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    if (i == g) break;
    const int bx = i % bw, by = i / bw;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !open_at(bx + dx, by + dy)) continue;
        // The start's and the goal's blocks join their neighbours as they are: the base is there.
        const std::int32_t to = (by + dy) * bw + bx + dx;
        if (i != s && to != g && !joined(bx, by, dx, dy)) continue;
        const std::int32_t j = (by + dy) * bw + bx + dx;
        const double c = cost[i] + (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
        if (!closed[j] && c < cost[j]) {
          cost[j] = c;
          parent[j] = i;
          open.push({c + octile(bx + dx, by + dy), j});
        }
      }
  }
  if (!closed[g]) return {};
  std::vector<std::pair<double, double>> points{{goal_x, goal_y}};
  for (std::int32_t i = parent[g]; i != -1 && i != s; i = parent[i])
    points.push_back({(i % bw + 0.5) * block, (i / bw + 0.5) * block});
  points.push_back({start_x, start_y});
  std::reverse(points.begin(), points.end());
  return GuideRoute(std::move(points));
}

}  // namespace mavi::planner
