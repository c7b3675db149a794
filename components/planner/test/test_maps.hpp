#pragma once
// The tests' maps, drawn with floor_plan::fill; every side on a cell boundary.
#include <cmath>

#include "floor_plan.hpp"

namespace mavi::planner::test {

// 4 m × 3 m at 0.02 m, closed by walls, cut at x ∈ [1.96, 2.04) by a wall with a doorway
// y ∈ [1.20, 1.20 + door) (door a multiple of 0.02 m).
inline mapping::OccupancyGrid doorway_map(double door) {
  mapping::OccupancyGrid g = floor_plan::empty_grid(4.0, 3.0, 0.02);
  floor_plan::fill(g, 0, 0, 4, 0.1);
  floor_plan::fill(g, 0, 2.9, 4, 3);
  floor_plan::fill(g, 0, 0, 0.1, 3);
  floor_plan::fill(g, 3.9, 0, 4, 3);
  floor_plan::fill(g, 1.96, 0, 2.04, 1.20);
  floor_plan::fill(g, 1.96, 1.20 + door, 2.04, 3);
  return g;
}

// A straight corridor 2 m wide (free y ∈ [1.0, 3.0)), 14 m long, at 0.05 m.
inline mapping::OccupancyGrid corridor_map() {
  mapping::OccupancyGrid g = floor_plan::empty_grid(14.0, 4.0, 0.05);
  floor_plan::fill(g, 0, 0.9, 14, 1.0);
  floor_plan::fill(g, 0, 3.0, 14, 3.1);
  return g;
}

// 12 m × 6 m at 0.05 m, free but for a disc of radius r around (6, 3).
inline mapping::OccupancyGrid disc_map(double r) {
  mapping::OccupancyGrid g = floor_plan::empty_grid(12.0, 6.0, 0.05);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      if (std::hypot((ix + 0.5) * g.resolution - 6.0, (iy + 0.5) * g.resolution - 3.0) <= r)
        g.data[std::size_t(iy) * g.width + ix] = 100;
  return g;
}

}  // namespace mavi::planner::test
