#pragma once
// New obstacles on the path ahead, from the lidar's newest returns (pure; no messages).
//
// The path is followed forward from its pose nearest the robot for `lookahead_m`, resampled every
// 10 cm (headings along the shorter arc); a return (in base_link, placed in map by the robot's
// pose) blocks it when it lies inside the footprint, grown by the planning margin, at one of those
// poses. A return on or next to an obstacle the map already has (within two cells) is that
// obstacle, seen from a pose a few centimetres off: only returns two cells clear of the map's
// obstacles are new. Whether enough returns block (one alone is noise more often than an obstacle)
// is the caller's rule.
#include <utility>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/occupancy_grid.hpp"

namespace mavi::planner {

struct PathBlockingParams {
  double lookahead_m = 2.0;
  double half_length = 0, half_width = 0;  // m: the footprint's, margin included
};

// The returns (x, y in map) that block `path` ahead of `robot`.
std::vector<std::pair<double, double>> returns_blocking_path(
    const PathBlockingParams& params, const std::vector<Pose2D>& path, const Pose2D& robot,
    const std::vector<std::pair<double, double>>& returns_base_link,
    const mapping::OccupancyGrid& map);

}  // namespace mavi::planner
