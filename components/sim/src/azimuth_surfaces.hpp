#pragma once
// What a camera centre sees around it in the extruded 2.5-D world, per azimuth: for each of
// `bins` horizontal directions (uniform in diamond angle, diamond_angle.hpp), the obstacles its
// 2-D ray passes in the map, nearest first — where it enters and leaves each (horizontal
// distance), its height, its colours and where along the entry face it enters (the texture's
// horizontal coordinate) — up to the first full-height wall (nothing behind it shows).
//
// Walked lazily and only as far as needed: a pixel's ray of slope σ (height gained per metre)
// from the camera's height z₀ is at z₀ + σ·d, and once that is below the floor or above the
// ceiling nothing further along can show, for no obstacle is higher than the ceiling. So a bin is
// walked when a pixel first asks for it, to where that pixel's ray leaves the room (steep rays:
// a few cells), and on from there when a flatter ray asks; a walk that reaches a full-height
// wall is complete. A fisheye's rays near the nadir cover every azimuth but only a few
// centimetres of each.
//
// The walk is the grid traversal of OccupancyMap::walk (Amanatides & Woo, "A Fast Voxel Traversal
// Algorithm for Ray Tracing", Eurographics 1987) on the map's copy (obstacle_grid.hpp), with
// empty space skipped: from a free cell of clearance r the walk jumps to where the ray leaves the
// free (2r − 1)-cell square around it (Cohen & Sheffer, "Proximity clouds — an acceleration
// technique for 3D grid traversal", The Visual Computer 1994, here in 2-D).
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "obstacle_grid.hpp"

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

  AzimuthSurfaces(const ObstacleGrid& grid, int bins, double max_range);

  // Starts a frame from the camera centre (x, y, z): every bin unwalked.
  void begin(double x, double y, double z);

  // A bin that has no surfaces and never needs walking (pixels outside a fisheye's circle).
  int empty_bin() const { return bins_; }

  // Per bin: in which frame it was walked and in which walked to its end (the last frame it was,
  // so most pixels check one number), how far (m), what it passes.
  struct Bin {
    std::uint32_t complete_frame = 0, frame = 0;
    float reach = 0;
    std::int32_t count = 0;
    std::array<Surface, kMaxSurfaces> surfaces;
  };
  // The bin, walked far enough for a ray of `slope` from the camera's height.
  const Bin& bin(int index, float slope) {
    const Bin& b = bins_state_[static_cast<std::size_t>(index)];
    if (b.complete_frame != frame_) {
      const float z = z_ + b.reach * slope;
      if (b.frame != frame_ || !(z <= -kMargin || z >= ceiling_ + kMargin)) extend(index, slope);
    }
    return b;
  }

 private:
  // Room for rounding (m) between where the ray is checked to have left the room and the walk.
  static constexpr float kMargin = 1e-3f;
  static constexpr float kComplete = std::numeric_limits<float>::infinity();
  // How far (m) a bin is walked at first at least: most walks then meet a full wall and are
  // complete, and the pixels after need not check how far.
  static constexpr double kFirstWalk = 3.0;

  // Where a bin's walk stands: the next cell boundaries it crosses in x and y (in cells along the
  // ray, as OccupancyMap::walk's t_max), the cell it is in, whether that is inside an obstacle.
  struct Walk {
    double t_max_x = 0, t_max_y = 0;
    std::int32_t cell = 0;
    bool inside = false;
  };

  void extend(int bin, float slope);
  void start(int bin);
  // Walks bin `bin` on to `range` (m), adding surfaces; sets its reach.
  void advance(int bin, double range);
  Surface enter(int bin, double d, std::int32_t cell, int axis) const;

  const ObstacleGrid& grid_;
  double max_range_;
  int bins_;
  std::vector<std::array<double, 2>> directions_;  // per bin, unit (cos, sin)

  double x_ = 0, y_ = 0, gx_ = 0, gy_ = 0;  // the camera centre, in m and in cells
  float z_ = 0, ceiling_ = 0;
  bool camera_blocked_ = false;
  std::uint32_t frame_ = 0;      // counts begin(); bins of other frames are unwalked
  std::vector<Bin> bins_state_;  // and the empty bin last
  std::vector<Walk> walks_;
};

}  // namespace mavi::sim::render
