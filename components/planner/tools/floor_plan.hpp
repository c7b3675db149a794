#pragma once
// Maps made in code, for the benchmark and the tests: a grid to draw on, rectangles on it, and a
// procedural office floor.
//
// office_floor(seed): a square floor (default 50 m at 0.05 m) inside a 0.15 m outer wall, cut by
// a 2 m corridor across and one along at seeded positions, the four quarters split recursively
// (binary space partition) into rooms of 3.5–9 m by 0.1 m walls, each wall with a door of
// 0.9–1.2 m (a long one sometimes with a second, so that there are loops), every room along a
// corridor opening onto it with probability 0.7 (and each quarter at least once), and up to
// four furniture blocks per room (desks, shelves, tables), kept 1.3 m from every door. The same
// seed gives the same floor.
#include <cstdint>

#include "mavi/mapping/occupancy_grid.hpp"

namespace mavi::planner::floor_plan {

// A free (0) grid of size_x × size_y metres.
mapping::OccupancyGrid empty_grid(double size_x, double size_y, double resolution);

// Sets the cells whose centres lie in [x0, x1) × [y0, y1) (grid frame, m) to `value`: a
// rectangle whose sides are multiples of the resolution covers exactly its cells.
void fill(mapping::OccupancyGrid& grid, double x0, double y0, double x1, double y1,
          std::int8_t value = 100);

mapping::OccupancyGrid office_floor(std::uint64_t seed, double size = 50.0,
                                    double resolution = 0.05);

}  // namespace mavi::planner::floor_plan
