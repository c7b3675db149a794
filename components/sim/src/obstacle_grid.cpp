#include "obstacle_grid.hpp"

#include <algorithm>
#include <array>
#include <cstring>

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

// An obstacle of this height and colour; its top is the colour a tenth darker.
ObstacleGrid::Look look_of(double height, const std::array<int, 3>& c) {
  return {static_cast<float>(height), packed(c),
          packed({c[0] * 9 / 10, c[1] * 9 / 10, c[2] * 9 / 10})};
}

}  // namespace

ObstacleGrid::ObstacleGrid(const OccupancyMap& map, std::vector<WorldRegion> regions,
                           double wall_height)
    : map_(map),
      regions_(std::move(regions)),
      wall_height_(wall_height),
      stride_(map.width() + 2),
      codes_(static_cast<std::size_t>(stride_) * (map.height() + 2), kFree),
      runs_(codes_.size(), 0) {
  for (std::size_t i = 0; i < regions_.size() && i + 2 < kLookUp; ++i) {
    region_looks_.push_back(look_of(regions_[i].wall_height, regions_[i].colour));
  }
  for (const auto& c : kPalette) palette_looks_.push_back(look_of(wall_height_, c));
}

std::uint8_t ObstacleGrid::region_code(int ix, int iy) const {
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

void ObstacleGrid::update() {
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
      codes_[static_cast<std::size_t>(index(ix, iy))] =
          !blocked ? kFree
                   : static_cast<std::uint8_t>(region_code(ix, iy) | (border ? kBorder : 0));
    }
  }
  compute_runs();
}

void ObstacleGrid::compute_runs() {
  // The chessboard distance transform in two raster passes (Rosenfeld & Pfaltz, "Sequential
  // operations in digital picture processing", J. ACM 1966): each cell takes the least of its
  // already visited 8-neighbours plus one, forward then backward; exact for this metric. Sources
  // (distance 0) are the border and the cells of the other kind, so one transform serves the
  // free cells and the blocked ones alike, given the kinds apart: a source is where the kind
  // changes between neighbours, each cell then at distance (1 + its distance to such a change).
  const int w = stride_, h = map_.height() + 2;
  const auto kind = [&](std::size_t i) {
    return codes_[i] & kBorder ? 2 : codes_[i] == kFree ? 0 : 1;
  };
  std::vector<int> d(codes_.size(), 1 << 20);
  const auto at = [&](int x, int y) -> int& { return d[static_cast<std::size_t>(y) * w + x]; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(y) * w + x;
      if (kind(i) == 2) {
        at(x, y) = 0;
        continue;
      }
      // Next to a cell of the other kind (or the border): the other kind is at distance 1.
      for (int dy = -1; dy <= 1 && at(x, y) > 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (kind(static_cast<std::size_t>(y + dy) * w + (x + dx)) != kind(i)) at(x, y) = 1;
        }
      }
    }
  }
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
  for (std::size_t i = 0; i < d.size(); ++i)
    runs_[i] = static_cast<std::uint8_t>(std::min(d[i], 255));
}

ObstacleGrid::Look ObstacleGrid::default_wall(double hx, double hy, int axis) const {
  return palette_looks_[hash3(fast_floor((hx - map_.origin_x()) / 4.0),
                              fast_floor((hy - map_.origin_y()) / 4.0), axis) %
                        palette_looks_.size()];
}

ObstacleGrid::Look ObstacleGrid::looked_up(std::int32_t index) const {
  const int ix = index % stride_ - 1, iy = index / stride_ - 1;
  const double res = map_.resolution();
  const double cx = map_.origin_x() + (ix + 0.5) * res, cy = map_.origin_y() + (iy + 0.5) * res;
  for (const WorldRegion& r : regions_) {
    if (r.contains(cx, cy)) return look_of(r.wall_height, r.colour);
  }
  return palette_looks_[0];  // not reached: the code says a region contains the cell
}

}  // namespace mavi::sim::render
