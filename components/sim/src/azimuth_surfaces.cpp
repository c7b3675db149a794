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
    directions_[static_cast<std::size_t>(i)] = {std::cos(angle), std::sin(angle)};
  }
  bins_state_.resize(static_cast<std::size_t>(bins) + 1);
  walks_.resize(bins_state_.size());
}

void AzimuthSurfaces::begin(double x, double y, double z) {
  const OccupancyMap& map = grid_.map();
  x_ = x;
  y_ = y;
  z_ = static_cast<float>(z);
  ceiling_ = static_cast<float>(grid_.wall_height());
  gx_ = (x - map.origin_x()) / map.resolution();
  gy_ = (y - map.origin_y()) / map.resolution();
  const int ix = static_cast<int>(std::floor(gx_)), iy = static_cast<int>(std::floor(gy_));
  camera_blocked_ = ix < 0 || iy < 0 || ix >= map.width() || iy >= map.height() ||
                    grid_.code(grid_.index(ix, iy)) != ObstacleGrid::kFree;
  ++frame_;
  bins_state_.back() = {frame_, frame_, kComplete, 0, {}};  // the empty bin
}

void AzimuthSurfaces::extend(int bin, float slope) {
  const Bin& state = bins_state_[static_cast<std::size_t>(bin)];
  const bool walked = state.frame == frame_;
  const float reached = state.reach;
  if (walked && reached == kComplete) return;
  // Where the ray is 2 margins below the floor or above the ceiling: z₀ + σ·d = −2m, or H + 2m.
  double need = max_range_;
  if (slope < 0) need = (-z_ - 2 * kMargin) / slope;
  if (slope > 0) need = (ceiling_ + 2 * kMargin - z_) / slope;
  // Further than asked, twice as far as before: the rows above the horizon ask for a little more
  // each, and a walk on costs more to set up than a few cells more of it.
  double range = std::max(need, walked ? 0.5 : kFirstWalk);
  if (!walked) {
    start(bin);
    if (state.reach == kComplete) return;  // the camera in a wall
  } else {
    range = std::max(range, 2.0 * reached);
  }
  advance(bin, std::min(range, max_range_));
}

Surface AzimuthSurfaces::enter(int bin, double d, std::int32_t cell, int axis) const {
  const auto& dir = directions_[static_cast<std::size_t>(bin)];
  const double hx = x_ + dir[0] * d, hy = y_ + dir[1] * d;
  const ObstacleGrid::Look look = grid_.look(cell, hx, hy, axis);
  return {static_cast<float>(d), static_cast<float>(d), static_cast<float>(axis == 0 ? hy : hx),
          look.height, look.side_rgb, look.top_rgb};
}

void AzimuthSurfaces::start(int bin) {
  const auto b = static_cast<std::size_t>(bin);
  Bin& state = bins_state_[b];
  state.frame = frame_;
  state.reach = 0;
  state.count = 0;
  if (camera_blocked_) {  // the camera inside an obstacle: it sees only that
    const ObstacleGrid::Look look = grid_.inside_look();
    state.surfaces[0] = {0, 0, 0, look.height, look.side_rgb, look.top_rgb};
    state.count = 1;
    state.reach = kComplete;
    state.complete_frame = frame_;
    return;
  }
  // As OccupancyMap::walk: in cell units from the map's lower-left corner, where the ray crosses
  // the first cell boundary in x (resp. y).
  const double dx = directions_[b][0], dy = directions_[b][1];
  const int ix = static_cast<int>(std::floor(gx_)), iy = static_cast<int>(std::floor(gy_));
  constexpr double kInf = 1e300;
  Walk& walk = walks_[b];
  walk.t_max_x = dx != 0 ? ((dx > 0 ? ix + 1 - gx_ : gx_ - ix) * std::fabs(1.0 / dx)) : kInf;
  walk.t_max_y = dy != 0 ? ((dy > 0 ? iy + 1 - gy_ : gy_ - iy) * std::fabs(1.0 / dy)) : kInf;
  walk.cell = grid_.index(ix, iy);
  walk.inside = false;
}

void AzimuthSurfaces::advance(int bin, double range) {
  const auto b = static_cast<std::size_t>(bin);
  Bin& state = bins_state_[b];
  Surface* const surfaces = state.surfaces.data();
  const double res = grid_.map().resolution();
  const double dx = directions_[b][0], dy = directions_[b][1];
  const double abs_dx = std::fabs(dx), abs_dy = std::fabs(dy);
  constexpr double kInf = 1e300;
  const double t_delta_x = dx != 0 ? std::fabs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0 ? std::fabs(1.0 / dy) : kInf;
  const std::int32_t next_x = dx > 0 ? 1 : -1, next_y = dy > 0 ? grid_.stride() : -grid_.stride();
  const double t_end = range / res;
  const std::uint8_t* const codes = grid_.codes();
  const std::uint8_t* const clearance = grid_.clearance();
  const double wall_height = grid_.wall_height();
  Walk w = walks_[b];
  const auto finish = [&](float reach) {
    walks_[b] = w;
    state.reach = reach;
    if (reach == kComplete) state.complete_frame = frame_;
  };
  // Outside an obstacle the walk goes on over free cells (code 0); inside, over blocked cells of
  // the map (1..0x7F): (code − low) < span as unsigned bytes.
  std::uint8_t low = w.inside ? 1 : 0, span = w.inside ? 0x7F : 1;
  for (;;) {
    if (!w.inside) {
      // Jump over the free square of side 2r − 1 around the cell, up to the boundary crossing
      // that leaves it: r − 1 crossings on from the next one along the axis it leaves by, and on
      // the other axis those crossings that come before (each 1/|d| apart, in cells).
      if (const int r = clearance[w.cell]; r >= 2) {
        const double exit_x = w.t_max_x + (r - 1) * t_delta_x;
        const double exit_y = w.t_max_y + (r - 1) * t_delta_y;
        const auto crossings_before = [&](double exit, double t_max, double abs_d) {
          if (!(t_max < exit)) return 0;
          const double n = (exit - t_max) * abs_d;
          const int k = static_cast<int>(n);
          return std::min(r - 1, k + (k < n));
        };
        int nx = r - 1, ny = r - 1;
        if (exit_x <= exit_y) {
          ny = crossings_before(exit_x, w.t_max_y, abs_dy);
        } else {
          nx = crossings_before(exit_y, w.t_max_x, abs_dx);
        }
        w.t_max_x += nx * t_delta_x;
        w.t_max_y += ny * t_delta_y;
        w.cell += nx * next_x + ny * next_y;
      }
    }
    // One step of OccupancyMap::walk: across the nearer of the next boundaries.
    const bool x_step = w.t_max_x < w.t_max_y;
    const double t = x_step ? w.t_max_x : w.t_max_y;
    if (t >= t_end) break;
    int axis;
    if (x_step) {
      w.t_max_x += t_delta_x;
      w.cell += next_x;
      axis = 0;
    } else {
      w.t_max_y += t_delta_y;
      w.cell += next_y;
      axis = 1;
    }
    const std::uint8_t code = codes[w.cell];
    if (static_cast<std::uint8_t>(code - low) < span) continue;
    const double d = t * res;
    if (code & ObstacleGrid::kBorder) {
      // Out of the map, where every cell is blocked: what the ray is in, or enters now, goes on
      // to the range; no walk goes further.
      if (!w.inside) surfaces[state.count++] = enter(bin, d, w.cell, axis);
      Surface& last = surfaces[state.count - 1];
      if (last.height < wall_height) last.d_out = static_cast<float>(max_range_);
      return finish(kComplete);
    }
    if (w.inside) {  // leaving an obstacle
      surfaces[state.count - 1].d_out = static_cast<float>(d);
      w.inside = false;
      low = 0, span = 1;
      if (state.count == kMaxSurfaces) return finish(kComplete);
      continue;
    }
    surfaces[state.count] = enter(bin, d, w.cell, axis);
    // A full wall: nothing behind it shows.
    if (surfaces[state.count++].height >= wall_height) return finish(kComplete);
    w.inside = true;
    low = 1, span = 0x7F;
  }
  // The range reached: an obstacle the ray is in ends there, as far as anyone asked.
  if (w.inside) surfaces[state.count - 1].d_out = static_cast<float>(range);
  finish(range < max_range_ ? static_cast<float>(range) : kComplete);
}

}  // namespace mavi::sim::render
