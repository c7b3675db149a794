#include "azimuth_surfaces.hpp"

#include <algorithm>
#include <cmath>

#include "diamond_angle.hpp"

namespace mavi::sim::render {

AzimuthSurfaces::AzimuthSurfaces(const ObstacleGrid& grid, int bins, double max_range)
    : grid_(grid), max_range_(max_range), bins_(bins) {
  // The direction of each bin's centre, as the pixels' diamond angle divides them.
  directions_.resize(static_cast<std::size_t>(bins));
  const double bin_width = 4.0 / bins;
  for (int i = 0; i < bins; ++i) {
    double ux, uy;
    diamond_direction((i + 0.5) * bin_width, ux, uy);
    const double angle = std::atan2(uy, ux);
    Direction& d = directions_[static_cast<std::size_t>(i)];
    d.dx = std::cos(angle);
    d.dy = std::sin(angle);
    // OccupancyMap::walk's t_delta, the distance between boundary crossings along each axis.
    constexpr double kInf = 1e300;
    d.t_delta_x = d.dx != 0 ? std::fabs(1.0 / d.dx) : kInf;
    d.t_delta_y = d.dy != 0 ? std::fabs(1.0 / d.dy) : kInf;
  }
  firsts_.resize(static_cast<std::size_t>(bins) + 1);
  further_.resize(static_cast<std::size_t>(bins) * (kMaxSurfaces - 1));
}

void AzimuthSurfaces::begin(double x, double y) {
  const OccupancyMap& map = grid_.map();
  x_ = x;
  y_ = y;
  gx_ = (x - map.origin_x()) / map.resolution();
  gy_ = (y - map.origin_y()) / map.resolution();
  const int ix = static_cast<int>(std::floor(gx_)), iy = static_cast<int>(std::floor(gy_));
  camera_blocked_ = ix < 0 || iy < 0 || ix >= map.width() || iy >= map.height() ||
                    grid_.code(grid_.index(ix, iy)) != ObstacleGrid::kFree;
  camera_cell_ = camera_blocked_ ? 0 : grid_.index(ix, iy);
  // In cells, how far the camera is from its cell's boundaries, ahead and behind on each axis.
  ahead_x_ = ix + 1 - gx_;
  behind_x_ = gx_ - ix;
  ahead_y_ = iy + 1 - gy_;
  behind_y_ = gy_ - iy;
  ++frame_;
  firsts_.back() = {frame_, 0, {}};  // the empty bin
}

Surface AzimuthSurfaces::enter(int bin, double d, std::int32_t cell, int axis) const {
  const Direction& dir = directions_[static_cast<std::size_t>(bin)];
  const double hx = x_ + dir.dx * d, hy = y_ + dir.dy * d;
  const ObstacleGrid::Look look = grid_.look(cell, hx, hy, axis);
  return {static_cast<float>(d), static_cast<float>(d), static_cast<float>(axis == 0 ? hy : hx),
          look.height,           look.side_rgb,         look.top_rgb};
}

void AzimuthSurfaces::walk(int bin) {
  const auto b = static_cast<std::size_t>(bin);
  // What the walk finds goes straight to the bin: the nearest to its First, the others after.
  First& first = firsts_[b];
  first.frame = frame_;
  first.count = 0;
  int& count = first.count;
  const auto found = [&](int k) -> Surface& {
    return k == 0 ? first.surface : further_[b * (kMaxSurfaces - 1) + k - 1];
  };
  if (camera_blocked_) {  // the camera inside an obstacle: it sees only that
    const ObstacleGrid::Look look = grid_.inside_look();
    found(count++) = {0, 0, 0, look.height, look.side_rgb, look.top_rgb};
    return;
  }
  // OccupancyMap::walk, step for step: in cell units from the map's lower-left corner; t_max:
  // where the ray crosses the next cell boundary in x (resp. y); t_delta: how far apart those are.
  const Direction& dir = directions_[b];
  const double t_delta_x = dir.t_delta_x, t_delta_y = dir.t_delta_y;
  const double abs_dx = std::fabs(dir.dx), abs_dy = std::fabs(dir.dy);
  double t_max_x = dir.dx != 0 ? (dir.dx > 0 ? ahead_x_ : behind_x_) * t_delta_x : t_delta_x;
  double t_max_y = dir.dy != 0 ? (dir.dy > 0 ? ahead_y_ : behind_y_) * t_delta_y : t_delta_y;
  const double res = grid_.map().resolution();
  const double t_end = max_range_ / res;
  const std::int32_t next_x = dir.dx > 0 ? 1 : -1;
  const std::int32_t next_y = dir.dy > 0 ? grid_.stride() : -grid_.stride();
  const std::uint8_t* const codes = grid_.codes();
  const std::uint8_t* const runs = grid_.runs();
  const double wall_height = grid_.wall_height();
  std::int32_t cell = camera_cell_;
  bool inside = false;
  // Outside an obstacle the walk goes on over free cells (code 0); inside, over blocked cells of
  // the map (1..0x7F): (code − low) < span as unsigned bytes.
  std::uint8_t low = 0, span = 1;
  for (;;) {
    // Jump over the square of side 2r − 1 around the cell, all free or all blocked (nothing to
    // note in it), up to the boundary crossing that leaves it: r − 1 crossings on from the next
    // one along the axis it leaves by, and on the other axis those that come before (each 1/|d|
    // apart, in cells).
    if (const int r = runs[cell]; r >= 2) {
      const double exit_x = t_max_x + (r - 1) * t_delta_x;
      const double exit_y = t_max_y + (r - 1) * t_delta_y;
      const auto crossings_before = [&](double exit, double t_max, double abs_d) {
        if (!(t_max < exit)) return 0;
        const double n = (exit - t_max) * abs_d;
        const int k = static_cast<int>(n);
        return std::min(r - 1, k + (k < n));
      };
      int nx = r - 1, ny = r - 1;
      if (exit_x <= exit_y) {
        ny = crossings_before(exit_x, t_max_y, abs_dy);
      } else {
        nx = crossings_before(exit_y, t_max_x, abs_dx);
      }
      t_max_x += nx * t_delta_x;
      t_max_y += ny * t_delta_y;
      cell += nx * next_x + ny * next_y;
    }
    // One step of OccupancyMap::walk: across the nearer of the next boundaries.
    double t;
    int axis;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_delta_x;
      cell += next_x;
      axis = 0;
    } else {
      t = t_max_y;
      t_max_y += t_delta_y;
      cell += next_y;
      axis = 1;
    }
    if (t >= t_end) break;
    const std::uint8_t code = codes[cell];
    if (static_cast<std::uint8_t>(code - low) < span) continue;
    const double d = t * res;
    if (code & ObstacleGrid::kBorder) {
      // Out of the map, where every cell is blocked: what the ray is in, or enters now, goes on
      // to the range.
      if (!inside) found(count++) = enter(bin, d, cell, axis);
      Surface& last = found(count - 1);
      if (last.height < wall_height) last.d_out = static_cast<float>(max_range_);
      return;
    }
    if (inside) {  // leaving an obstacle
      found(count - 1).d_out = static_cast<float>(d);
      inside = false;
      low = 0, span = 1;
      if (count == kMaxSurfaces) return;
      continue;
    }
    Surface& entered = found(count++);
    entered = enter(bin, d, cell, axis);
    // A full wall: nothing behind it shows.
    if (entered.height >= wall_height) return;
    inside = true;
    low = 1, span = 0x7F;
  }
  // The range reached: an obstacle the ray is in ends there.
  if (inside) found(count - 1).d_out = static_cast<float>(max_range_);
}

}  // namespace mavi::sim::render
