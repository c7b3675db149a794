#pragma once
// The picture mavi_plan_offline draws: the map (free white, unknown grey, occupied black), the
// inflation (where the base's centre can never be, distance < r_i + margin, shaded red; where it
// depends on the heading, < r_c + margin, a lighter red), the reference path in green, the
// planned path in blue, the start as a blue and the goal as a red dot.
#include <string>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/occupancy_grid.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner {

// Paths and poses in the map frame. Returns false if the file could not be written.
bool write_plan_png(const std::string& file, const mapping::OccupancyGrid& grid,
                    const PlanningMap& map, const std::vector<Pose2D>& planned,
                    const std::vector<Pose2D>& reference, const Pose2D& start, const Pose2D& goal);

}  // namespace mavi::planner
