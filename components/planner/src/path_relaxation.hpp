#pragma once
// Relaxing a path against the clearance cost: shortcuts (PathSimplifier) only ever straighten a
// path, so one that runs along a wall stays there however much room there is beside it. Here the
// path is first cut into pieces of at most `spacing_m`, then each inner vertex is moved sideways
// (across the direction of its neighbours), by steps of 0.2, 0.1 and 0.05 m, whenever that lowers
// the objective (motion_cost.hpp) and both motions stay valid (path_check.hpp) — coordinate descent
// on the objective, like an elastic band (Quinlan & Khatib 1993) without its forces. Then the
// headings turn evenly from the start's to the goal's where that fits. Last, vertices
// whose removal keeps the path valid and does not raise its cost are dropped. No randomness; the
// path stays valid throughout. Grid frame.
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner::detail {

void relax_path(const PlanningMap& map, std::vector<Pose2D>& path, double weight,
                double spacing_m = 0.5, unsigned max_sweeps = 8);

}  // namespace mavi::planner::detail
