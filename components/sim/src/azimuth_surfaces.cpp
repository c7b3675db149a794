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
  stride_ = map_.width() + 2;
  codes_.assign(static_cast<std::size_t>(stride_) * (map_.height() + 2), 0);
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
}

void AzimuthSurfaces::begin(double x, double y, double z) {
  x_ = x;
  y_ = y;
  z_ = static_cast<float>(z);
  ceiling_ = static_cast<float>(wall_height_);
  const double res = map_.resolution();
  const int ix = static_cast<int>(std::floor((x - map_.origin_x()) / res));
  const int iy = static_cast<int>(std::floor((y - map_.origin_y()) / res));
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
  // At least twice as far as before: a bin that flatter and flatter rays ask for (the rows above
  // the horizon, top down) is walked a few times, not once per row.
  double range = std::max(need, 0.25);
  if (!std::isnan(reached)) range = std::max(range, 2.0 * reached);
  walk(bin, std::min(range, max_range_));
}

Surface AzimuthSurfaces::enter(int bin, double d, int ix, int iy, int axis,
                               std::uint8_t code) const {
  const auto& dir = directions_[static_cast<std::size_t>(bin)];
  const double hx = x_ + dir[0] * d, hy = y_ + dir[1] * d;
  Surface f;
  f.d_in = f.d_out = static_cast<float>(d);
  f.s = static_cast<float>(axis == 0 ? hy : hx);
  code &= static_cast<std::uint8_t>(~kBorder);
  if (code == kLookUp) {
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

void AzimuthSurfaces::walk(int bin, double range) {
  const auto b = static_cast<std::size_t>(bin);
  first_[b] = static_cast<std::int32_t>(pool_.size());
  count_[b] = 0;
  reach_[b] = kComplete;
  if (camera_blocked_) {  // the camera inside an obstacle: it sees only that
    pool_.push_back({0, 0, 0, static_cast<float>(wall_height_), packed(kPalette[0]),
                     packed_top(kPalette[0])});
    count_[b] = 1;
    return;
  }
  // OccupancyMap::walk, step for step, on the copy: in cell units from the map's lower-left
  // corner; t_max: where the ray crosses the next cell boundary in x (resp. y); t_delta: how far
  // apart those are.
  const double res = map_.resolution();
  const double gx = (x_ - map_.origin_x()) / res, gy = (y_ - map_.origin_y()) / res;
  const double dx = directions_[b][0], dy = directions_[b][1];
  int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  constexpr double kInf = 1e300;
  const double t_delta_x = dx != 0 ? std::fabs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0 ? std::fabs(1.0 / dy) : kInf;
  double t_max_x = dx != 0 ? ((dx > 0 ? ix + 1 - gx : gx - ix) * t_delta_x) : kInf;
  double t_max_y = dy != 0 ? ((dy > 0 ? iy + 1 - gy : gy - iy) * t_delta_y) : kInf;
  const double t_end = range / res;
  const std::uint8_t* code = codes_.data() + static_cast<std::size_t>(iy + 1) * stride_ + ix + 1;
  const std::ptrdiff_t next_x = step_x, next_y = static_cast<std::ptrdiff_t>(step_y) * stride_;
  bool inside = false;
  // Outside an obstacle the walk goes on over free cells (code 0); inside, over blocked cells of
  // the map (1..0x7F): (code − low) < span as unsigned bytes.
  std::uint8_t low = 0, span = 1;
  for (;;) {
    double t;
    int axis;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_delta_x;
      ix += step_x;
      code += next_x;
      axis = 0;
    } else {
      t = t_max_y;
      t_max_y += t_delta_y;
      iy += step_y;
      code += next_y;
      axis = 1;
    }
    if (t >= t_end) break;
    if (static_cast<std::uint8_t>(*code - low) < span) continue;
    const double d = t * res;
    if (*code & kBorder) {
      // Out of the map, where every cell is blocked: what the ray is in, or enters now, goes on
      // to the range; no walk goes further.
      if (!inside) {
        pool_.push_back(enter(bin, d, ix, iy, axis, *code));
        ++count_[b];
      }
      if (pool_.back().height < wall_height_) pool_.back().d_out = static_cast<float>(max_range_);
      return;
    }
    if (inside) {  // leaving an obstacle
      pool_.back().d_out = static_cast<float>(d);
      inside = false;
      low = 0, span = 1;
      if (count_[b] == kMaxSurfaces) return;
      continue;
    }
    pool_.push_back(enter(bin, d, ix, iy, axis, *code));
    ++count_[b];
    if (pool_.back().height >= wall_height_) return;  // a full wall: nothing behind it shows
    inside = true;
    low = 1, span = 0x7F;
  }
  if (inside) pool_.back().d_out = static_cast<float>(range);
  if (range < max_range_) reach_[b] = static_cast<float>(range);
}

}  // namespace mavi::sim::render
