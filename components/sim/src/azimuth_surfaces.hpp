#pragma once
// What a camera centre sees around it in the extruded 2.5-D world, per azimuth: for each of
// `bins` horizontal directions (uniform in diamond angle, diamond_angle.hpp), the obstacles its
// 2-D ray passes in the map, nearest first — where it enters and leaves each (horizontal
// distance), its height, its colours and where along the entry face it enters (the texture's
// horizontal coordinate) — up to the first full-height wall (nothing behind it shows), at most
// kMaxSurfaces of them, within max_range.
//
// A bin is walked once per frame, when a pixel first looks at it: a pinhole's view needs a fifth
// of them. (Walking only as far as each pixel's ray stays in the room, and on when a flatter ray
// asks, saves nothing measurable in the default flat once empty space is skipped as below.)
//
// The walk is the grid traversal of OccupancyMap::walk (Amanatides & Woo, "A Fast Voxel Traversal
// Algorithm for Ray Tracing", Eurographics 1987) on the map's copy (obstacle_grid.hpp), skipping
// what it need not look at: from a cell whose run is r the walk jumps to where the ray leaves the
// (2r − 1)-cell square around it, all free or all inside an obstacle (Cohen & Sheffer, "Proximity
// clouds — an acceleration technique for 3D grid traversal", The Visual Computer 1994, here in
// 2-D and for the inside of obstacles too).
#include <array>
#include <cstdint>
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

  // Starts a frame from the camera centre (x, y): every bin unwalked.
  void begin(double x, double y);

  // A bin that has no surfaces and never needs walking (pixels outside a fisheye's circle).
  int empty_bin() const { return bins_; }

  // What the pixels' loop reads, per bin: in which frame it was walked, how many surfaces it has
  // and the nearest — 32 bytes, so that a row's bins stay in L1 for the next row.
  struct First {
    std::uint32_t frame = 0;
    std::int32_t count = 0;
    Surface surface;
  };
  // Per bin; a bin whose First is not of this frame() is to be walked first.
  const First* firsts() const { return firsts_.data(); }
  std::uint32_t frame() const { return frame_; }
  void walk(int bin);
  // The bin's further surfaces, 1 .. count − 1 (after first()).
  const Surface& further(int bin, int k) const {
    return further_[static_cast<std::size_t>(bin) * (kMaxSurfaces - 1) + k - 1];
  }

 private:
  // The obstacle entered at distance `d` (m) through a face perpendicular to `axis`, into cell
  // `cell`.
  Surface enter(int bin, double d, std::int32_t cell, int axis) const;

  const ObstacleGrid& grid_;
  double max_range_;
  int bins_;
  // Per bin: the unit direction of its centre, and how far apart its ray crosses cell boundaries
  // along x and along y (in cells).
  struct Direction {
    double dx, dy, t_delta_x, t_delta_y;
  };
  std::vector<Direction> directions_;

  double x_ = 0, y_ = 0, gx_ = 0, gy_ = 0;  // the camera centre, in m and in cells
  double ahead_x_ = 0, behind_x_ = 0, ahead_y_ = 0, behind_y_ = 0;
  bool camera_blocked_ = false;
  std::int32_t camera_cell_ = 0;
  std::uint32_t frame_ = 0;       // counts begin(); bins of other frames are unwalked
  std::vector<First> firsts_;     // per bin, and the empty bin last
  std::vector<Surface> further_;  // per bin, kMaxSurfaces − 1
};

}  // namespace mavi::sim::render
