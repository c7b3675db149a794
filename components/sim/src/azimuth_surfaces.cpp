#include "azimuth_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "diamond_angle.hpp"
#include "render_texture.hpp"

namespace mavi::sim::render {
namespace {

constexpr std::array<std::array<int, 3>, 8> kPalette{{{200, 190, 170},
                                                      {170, 190, 210},
                                                      {210, 180, 160},
                                                      {180, 210, 180},
                                                      {220, 210, 150},
                                                      {190, 170, 200},
                                                      {160, 160, 160},
                                                      {210, 200, 190}}};

std::uint32_t packed(const std::array<int, 3>& c) {
  const auto byte = [](int v) { return static_cast<std::uint32_t>(std::clamp(v, 0, 255)); };
  return byte(c[0]) | byte(c[1]) << 8 | byte(c[2]) << 16;
}

// An obstacle's top is its colour a tenth darker.
std::uint32_t packed_top(const std::array<int, 3>& c) {
  return packed({c[0] * 9 / 10, c[1] * 9 / 10, c[2] * 9 / 10});
}

// Region codes of the map's copy: 0 free, 1 a wall of the default height and colour, 2 + i
// region i, kLookUp a region beyond those (looked up when entered); kBorder marks the cells around
// the map (anything outside the map is blocked).
constexpr std::uint8_t kDefaultWall = 1;
constexpr std::uint8_t kLookUp = 0x7F;
constexpr std::uint8_t kBorder = 0x80;

}  // namespace

AzimuthSurfaces::AzimuthSurfaces(const OccupancyMap& map, std::vector<WorldRegion> regions,
                                 double wall_height, int bins, double max_range)
    : map_(map),
      regions_(std::move(regions)),
      wall_height_(wall_height),
      max_range_(max_range),
      bins_(bins) {
  // The direction of each bin's centre, as the pixels' diamond angle divides them.
  directions_.resize(static_cast<std::size_t>(bins));
  const double bin_width = 4.0 / bins;
  for (int i = 0; i < bins; ++i) {
    double ux, uy;
    diamond_direction((i + 0.5) * bin_width, ux, uy);
    const double angle = std::atan2(uy, ux);
    directions_[static_cast<std::size_t>(i)] = {std::cos(angle), std::sin(angle)};
  }
  reach_.resize(static_cast<std::size_t>(bins) + 1);
  first_.assign(reach_.size(), 0);
  count_.assign(reach_.size(), 0);
  walks_.resize(reach_.size());
  stride_ = map_.width() + 2;
  codes_.assign(static_cast<std::size_t>(stride_) * (map_.height() + 2), 0);
  clearance_.assign(codes_.size(), 0);
}

std::uint8_t AzimuthSurfaces::region_code(int ix, int iy) const {
  // The region is the one the cell's centre lies in (an entry point is on the cell's edge, and
  // rounding may put it just outside a region's box).
  const double res = map_.resolution();
  const double cx = map_.origin_x() + (ix + 0.5) * res, cy = map_.origin_y() + (iy + 0.5) * res;
  for (std::size_t i = 0; i < regions_.size(); ++i) {
    if (regions_[i].contains(cx, cy)) {
      return i + 2 < kLookUp ? static_cast<std::uint8_t>(i + 2) : kLookUp;
    }
  }
  return kDefaultWall;
}

void AzimuthSurfaces::update_map() {
  map_.copy_cells(fresh_);
  if (fresh_.size() == cells_.size() &&
      std::memcmp(fresh_.data(), cells_.data(), cells_.size() * sizeof(OccupancyMap::Cell)) == 0) {
    return;
  }
  cells_.swap(fresh_);
  const int w = map_.width(), h = map_.height();
  for (int iy = -1; iy <= h; ++iy) {
    for (int ix = -1; ix <= w; ++ix) {
      const bool border = ix < 0 || iy < 0 || ix >= w || iy >= h;
      const bool blocked =
          border || cells_[static_cast<std::size_t>(iy) * w + ix] != OccupancyMap::Cell::kFree;
      codes_[static_cast<std::size_t>(iy + 1) * stride_ + (ix + 1)] =
          !blocked ? 0
                   : static_cast<std::uint8_t>(region_code(ix, iy) | (border ? kBorder : 0));
    }
  }
  compute_clearance();
}

void AzimuthSurfaces::compute_clearance() {
  // The chessboard distance transform in two raster passes (Rosenfeld & Pfaltz, "Sequential
  // operations in digital picture processing", J. ACM 1966): each cell takes the least of its
  // already visited 8-neighbours plus one, forward then backward; exact for this metric. The
  // border is blocked, so every free cell ends up with a finite clearance.
  const int w = stride_, h = map_.height() + 2;
  std::vector<int> d(codes_.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = codes_[i] == 0 ? 1 << 20 : 0;
  const auto at = [&](int x, int y) -> int& { return d[static_cast<std::size_t>(y) * w + x]; };
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) {
      at(x, y) = std::min({at(x, y), at(x - 1, y) + 1, at(x - 1, y - 1) + 1, at(x, y - 1) + 1,
                           at(x + 1, y - 1) + 1});
    }
  }
  for (int y = h - 2; y >= 1; --y) {
    for (int x = w - 2; x >= 1; --x) {
      at(x, y) = std::min({at(x, y), at(x + 1, y) + 1, at(x + 1, y + 1) + 1, at(x, y + 1) + 1,
                           at(x - 1, y + 1) + 1});
    }
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    clearance_[i] = static_cast<std::uint8_t>(std::min(d[i], 255));
  }
}

void AzimuthSurfaces::begin(double x, double y, double z) {
  x_ = x;
  y_ = y;
  z_ = static_cast<float>(z);
  ceiling_ = static_cast<float>(wall_height_);
  const double res = map_.resolution();
  gx_ = (x - map_.origin_x()) / res;
  gy_ = (y - map_.origin_y()) / res;
  const int ix = static_cast<int>(std::floor(gx_)), iy = static_cast<int>(std::floor(gy_));
  camera_blocked_ = ix < 0 || iy < 0 || ix >= map_.width() || iy >= map_.height() ||
                    codes_[static_cast<std::size_t>(iy + 1) * stride_ + (ix + 1)] != 0;
  std::fill(reach_.begin(), reach_.end(), std::numeric_limits<float>::quiet_NaN());
  reach_.back() = kComplete;  // the empty bin
  count_.back() = 0;
  pool_.clear();
}

void AzimuthSurfaces::extend(int bin, float slope) {
  const float reached = reach_[static_cast<std::size_t>(bin)];
  if (reached == kComplete) return;
  // Where the ray is 2 margins below the floor or above the ceiling: z₀ + σ·d = −2m, or H + 2m.
  double need = max_range_;
  if (slope < 0) need = (-z_ - 2 * kMargin) / slope;
  if (slope > 0) need = (ceiling_ + 2 * kMargin - z_) / slope;
  // A little further than asked: the rows above the horizon ask for a little more each.
  double range = std::max(need, 0.25);
  if (std::isnan(reached)) {
    start(bin);
    if (reach_[static_cast<std::size_t>(bin)] == kComplete) return;  // the camera in a wall
  } else {
    range = std::max(range, 1.25 * reached);
  }
  advance(bin, std::min(range, max_range_));
}

Surface AzimuthSurfaces::enter(int bin, double d, std::int32_t cell, int axis,
                               std::uint8_t code) const {
  const auto& dir = directions_[static_cast<std::size_t>(bin)];
  const double hx = x_ + dir[0] * d, hy = y_ + dir[1] * d;
  Surface f;
  f.d_in = f.d_out = static_cast<float>(d);
  f.s = static_cast<float>(axis == 0 ? hy : hx);
  code &= static_cast<std::uint8_t>(~kBorder);
  if (code == kLookUp) {
    const int ix = cell % stride_ - 1, iy = cell / stride_ - 1;
    const double res = map_.resolution();
    const double cx = map_.origin_x() + (ix + 0.5) * res, cy = map_.origin_y() + (iy + 0.5) * res;
    code = kDefaultWall;
    for (std::size_t i = 0; i < regions_.size(); ++i) {
      if (regions_[i].contains(cx, cy)) {
        f.height = static_cast<float>(regions_[i].wall_height);
        f.side_rgb = packed(regions_[i].colour);
        f.top_rgb = packed_top(regions_[i].colour);
        return f;
      }
    }
  }
  if (code == kDefaultWall) {
    // Walls are coloured by 4 m blocks of the map, and by the face's orientation.
    const auto& c =
        kPalette[hash3(fast_floor((hx - map_.origin_x()) / 4.0),
                       fast_floor((hy - map_.origin_y()) / 4.0), axis) %
                 kPalette.size()];
    f.height = static_cast<float>(wall_height_);
    f.side_rgb = packed(c);
    f.top_rgb = packed_top(c);
  } else {
    const WorldRegion& r = regions_[code - 2u];
    f.height = static_cast<float>(r.wall_height);
    f.side_rgb = packed(r.colour);
    f.top_rgb = packed_top(r.colour);
  }
  return f;
}

void AzimuthSurfaces::start(int bin) {
  const auto b = static_cast<std::size_t>(bin);
  first_[b] = static_cast<std::int32_t>(pool_.size());
  count_[b] = 0;
  reach_[b] = 0;
  if (camera_blocked_) {  // the camera inside an obstacle: it sees only that
    pool_.push_back({0, 0, 0, static_cast<float>(wall_height_), packed(kPalette[0]),
                     packed_top(kPalette[0])});
    count_[b] = 1;
    reach_[b] = kComplete;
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
  walk.cell = (iy + 1) * stride_ + ix + 1;
  walk.inside = false;
}

void AzimuthSurfaces::advance(int bin, double range) {
  const auto b = static_cast<std::size_t>(bin);
  // The bin's surfaces stay together at the pool's end while it grows (≤ kMaxSurfaces to move).
  if (first_[b] + count_[b] != static_cast<std::int32_t>(pool_.size())) {
    const auto from = static_cast<std::size_t>(first_[b]);
    first_[b] = static_cast<std::int32_t>(pool_.size());
    for (int k = 0; k < count_[b]; ++k) pool_.push_back(pool_[from + k]);
  }
  const double res = map_.resolution();
  const double dx = directions_[b][0], dy = directions_[b][1];
  const double abs_dx = std::fabs(dx), abs_dy = std::fabs(dy);
  constexpr double kInf = 1e300;
  const double t_delta_x = dx != 0 ? std::fabs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0 ? std::fabs(1.0 / dy) : kInf;
  const std::int32_t next_x = dx > 0 ? 1 : -1, next_y = dy > 0 ? stride_ : -stride_;
  const double t_end = range / res;
  Walk w = walks_[b];
  const auto finish = [&](float reach) {
    walks_[b] = w;
    reach_[b] = reach;
  };
  // Outside an obstacle the walk goes on over free cells (code 0); inside, over blocked cells of
  // the map (1..0x7F): (code − low) < span as unsigned bytes.
  std::uint8_t low = w.inside ? 1 : 0, span = w.inside ? 0x7F : 1;
  for (;;) {
    if (!w.inside) {
      // Jump over the free square of side 2r − 1 around the cell, up to the boundary crossing
      // that leaves it: r − 1 crossings on from the next one along the axis it leaves by, and on
      // the other axis those crossings that come before (each 1/|d| apart, in cells).
      if (const int r = clearance_[static_cast<std::size_t>(w.cell)]; r >= 2) {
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
    const std::uint8_t code = codes_[static_cast<std::size_t>(w.cell)];
    if (static_cast<std::uint8_t>(code - low) < span) continue;
    const double d = t * res;
    if (code & kBorder) {
      // Out of the map, where every cell is blocked: what the ray is in, or enters now, goes on
      // to the range; no walk goes further.
      if (!w.inside) {
        pool_.push_back(enter(bin, d, w.cell, axis, code));
        ++count_[b];
      }
      if (pool_.back().height < wall_height_) pool_.back().d_out = static_cast<float>(max_range_);
      return finish(kComplete);
    }
    if (w.inside) {  // leaving an obstacle
      pool_.back().d_out = static_cast<float>(d);
      w.inside = false;
      low = 0, span = 1;
      if (count_[b] == kMaxSurfaces) return finish(kComplete);
      continue;
    }
    pool_.push_back(enter(bin, d, w.cell, axis, code));
    ++count_[b];
    // A full wall: nothing behind it shows.
    if (pool_.back().height >= wall_height_) return finish(kComplete);
    w.inside = true;
    low = 1, span = 0x7F;
  }
  // The range reached: an obstacle the ray is in ends there, as far as anyone asked.
  if (w.inside) pool_.back().d_out = static_cast<float>(range);
  finish(range < max_range_ ? static_cast<float>(range) : kComplete);
}

}  // namespace mavi::sim::render
