#pragma once
// The map as the renderer walks it: a copy, taken once per stereo pair so that a frame is
// consistent while obstacles are placed, with a one-cell border around it (outside the map
// everything is blocked, occupancy_map.hpp). Each cell knows what blocks it — its region
// (world_regions.hpp), looked up once per map change rather than at every ray's entry — and its
// run r: the Chebyshev distance to the nearest cell of the other kind (free or blocked; the
// border counts as other to both), so that the (2r − 1)-cell square around it is all free or all
// blocked and a walk has nothing to note in it (azimuth_surfaces.hpp jumps over it).
#include <cstdint>
#include <vector>

#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/world_regions.hpp"

namespace mavi::sim::render {

class ObstacleGrid {
 public:
  // Cell codes: free, a wall of the default height and colour, 2 + i for region i, a region
  // beyond those (looked up when entered); the cells around the map also carry kBorder.
  static constexpr std::uint8_t kFree = 0, kDefaultWall = 1, kLookUp = 0x7F, kBorder = 0x80;

  ObstacleGrid(const OccupancyMap& map, std::vector<WorldRegion> regions, double wall_height);

  // Copies the map; where it changed (or the first time), redoes the codes and the clearance.
  void update();

  const OccupancyMap& map() const { return map_; }
  double wall_height() const { return wall_height_; }
  // Cells are indexed row-major with the border: cell (ix, iy) for ix, iy in −1 .. size.
  int stride() const { return stride_; }
  std::int32_t index(int ix, int iy) const { return (iy + 1) * stride_ + ix + 1; }
  std::uint8_t code(std::int32_t index) const { return codes_[static_cast<std::size_t>(index)]; }
  const std::uint8_t* codes() const { return codes_.data(); }
  const std::uint8_t* runs() const { return runs_.data(); }

  // What a ray sees of the obstacle it enters at (hx, hy), into cell `index`, through a face
  // perpendicular to x (axis 0) or y (1). Colours packed r | g << 8 | b << 16.
  struct Look {
    float height;
    std::uint32_t side_rgb, top_rgb;
  };
  Look look(std::int32_t index, double hx, double hy, int axis) const {
    const std::uint8_t c = code(index) & static_cast<std::uint8_t>(~kBorder);
    return c == kDefaultWall ? default_wall(hx, hy, axis)
           : c == kLookUp    ? looked_up(index)
                             : region_looks_[c - 2u];
  }
  // What a camera inside an obstacle sees all around.
  Look inside_look() const { return palette_looks_[0]; }

 private:
  std::uint8_t region_code(int ix, int iy) const;
  // Walls are coloured by 4 m blocks of the map, and by the face's orientation.
  Look default_wall(double hx, double hy, int axis) const;
  Look looked_up(std::int32_t index) const;  // a region beyond the codes'

  void compute_runs();

  const OccupancyMap& map_;
  std::vector<WorldRegion> regions_;
  std::vector<Look> region_looks_;  // per region with a code
  std::vector<Look> palette_looks_;
  double wall_height_;
  int stride_;
  std::vector<OccupancyMap::Cell> cells_, fresh_;  // the map as last copied, and the new copy
  std::vector<std::uint8_t> codes_, runs_;         // runs at most 255, 0 on the border
};

}  // namespace mavi::sim::render
