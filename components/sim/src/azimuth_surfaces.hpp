#pragma once
// What a camera centre sees around it in the extruded 2.5-D world, per azimuth: for each of
// `bins` horizontal directions (uniform in diamond angle, diamond_angle.hpp), the obstacles its
// 2-D ray passes through the map, nearest first — where it enters and leaves each (horizontal
// distance), its height, colours and where along the entry face it enters (the texture's
// horizontal coordinate) — up to the first full-height wall (then nothing behind shows).
//
// Walked lazily and only as far as needed: a pixel's ray of slope σ (height gained per metre)
// from the camera's height z₀ is at z₀ + σ·d, and once that is below the floor or above the
// ceiling nothing further along can show, for no obstacle is higher than the ceiling. So a bin is
// walked when a pixel first asks for it, to where that pixel's ray leaves the room (steep rays:
// a few cells), and on from there when a flatter ray asks; a walk that reaches a full-height
// wall is complete. A fisheye's rays near the nadir cover every azimuth but only a few
// centimetres of each.
//
// The walk is the grid traversal of OccupancyMap::walk (Amanatides & Woo 1987), in the same
// arithmetic, on a copy of the map taken once per stereo pair (so that a frame is consistent while
// obstacles are placed) in which every cell already knows its region (world_regions.hpp), and
// with empty space skipped: each free cell also knows its clearance r, the Chebyshev distance to
// the nearest blocked cell, so the (2r − 1)-cell square around it is free and the walk jumps to
// where the ray leaves that square (Cohen & Sheffer, "Proximity clouds — an acceleration technique
// for 3D grid traversal", The Visual Computer 1994, in 2-D).
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/world_regions.hpp"

namespace mavi::sim::render {

// An obstacle on a bin's ray. Colours are rgb packed r | g << 8 | b << 16.
struct Surface {
  float d_in = 0, d_out = 0;  // m, horizontal distances where the ray enters and leaves it
  float s = 0;                // m, the entry point's coordinate along the face
  float height = 0;           // m
  std::uint32_t side_rgb = 0, top_rgb = 0;
};

class AzimuthSurfaces {
 public:
  static constexpr int kMaxSurfaces = 4;  // per bin; further obstacles do not show

  AzimuthSurfaces(const OccupancyMap& map, std::vector<WorldRegion> regions, double wall_height,
                  int bins, double max_range);

  // Copies the map (and redoes each cell's region where it changed): once per stereo pair.
  void update_map();
  // Starts a frame from the camera centre (x, y, z): every bin unwalked.
  void begin(double x, double y, double z);

  // A bin that has no surfaces and never needs walking (pixels outside a fisheye's circle).
  int empty_bin() const { return bins_; }

  struct Span {
    const Surface* first;
    int count;
  };
  // The bin's surfaces, walked far enough for a ray of `slope` from the camera's height.
  Span surfaces(int bin, float slope) {
    const float z = z_ + reach_[static_cast<std::size_t>(bin)] * slope;
    if (!(z <= -kMargin || z >= ceiling_ + kMargin)) extend(bin, slope);  // NaN: not yet walked
    const auto b = static_cast<std::size_t>(bin);
    return {pool_.data() + first_[b], count_[b]};
  }

 private:
  // Room for rounding (m) between where the ray is checked to have left the room and the walk.
  static constexpr float kMargin = 1e-3f;
  static constexpr float kComplete = std::numeric_limits<float>::infinity();

  void extend(int bin, float slope);
  // Where a bin's walk stands: the next cell boundaries it crosses in x and y (in cells along the
  // ray, as OccupancyMap::walk's t_max), the cell it is in (an index into codes_), whether that is
  // inside an obstacle.
  struct Walk {
    double t_max_x = 0, t_max_y = 0;
    std::int32_t cell = 0;
    bool inside = false;
  };
  void start(int bin);
  // Walks bin `bin` on to `range` (m), adding surfaces; sets its reach.
  void advance(int bin, double range);
  // The obstacle entered at distance `d` (m) through a face perpendicular to `axis`, into cell
  // `cell` of region code `code`.
  Surface enter(int bin, double d, std::int32_t cell, int axis, std::uint8_t code) const;
  std::uint8_t region_code(int ix, int iy) const;
  void compute_clearance();

  const OccupancyMap& map_;
  std::vector<WorldRegion> regions_;
  double wall_height_, max_range_;
  int bins_;
  std::vector<std::array<double, 2>> directions_;  // per bin, unit (cos, sin)

  // The map's copy: the cells as last read, and per cell (with a one-cell border around the map,
  // row-major, stride width + 2) 0 where free, else the region code of what blocks it; and the
  // free cells' clearance (0 where blocked, at most 255).
  std::vector<OccupancyMap::Cell> cells_, fresh_;
  std::vector<std::uint8_t> codes_, clearance_;
  int stride_ = 0;

  // The frame: the camera centre, in the map and in cells.
  double x_ = 0, y_ = 0, gx_ = 0, gy_ = 0;
  float z_ = 0, ceiling_ = 0;
  bool camera_blocked_ = false;
  // Per bin (and the empty bin): how far it is walked (NaN: not yet; kComplete: to its end) and
  // its surfaces, pool_[first_ .. first_ + count_).
  std::vector<float> reach_;
  std::vector<std::int32_t> first_;
  std::vector<std::int32_t> count_;
  std::vector<Walk> walks_;
  std::vector<Surface> pool_;
};

}  // namespace mavi::sim::render
