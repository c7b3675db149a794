#pragma once
// A plain occupancy grid as nav_msgs/OccupancyGrid and map_server carry it: row-major from the
// cell at the origin (the lower-left corner in the map frame), x along a row, y across rows;
// values −1 unknown, 0 free … 100 occupied.
#include <cstdint>
#include <vector>

namespace mavi::mapping {

struct OccupancyGrid {
  double resolution = 0.05;                           // m per cell
  double origin_x = 0, origin_y = 0, origin_yaw = 0;  // pose of cell (0, 0)'s lower-left corner
  int width = 0, height = 0;                          // cells
  std::vector<std::int8_t> data;                      // width × height, −1 or 0…100

  std::int8_t at(int ix, int iy) const { return data[static_cast<std::size_t>(iy) * width + ix]; }
};

}  // namespace mavi::mapping
