#pragma once
// Checking motions and paths against the planning map at its resolution. A straight motion
// between two poses moves x, y linearly and the heading along the shorter arc (as OMPL's SE2
// space interpolates); it is checked at n + 1 evenly spaced poses, n chosen so that no point of
// the footprint moves more than one cell between two checks: n = ⌈(|Δxy| + r_c·|Δyaw|) / res⌉.
// So at every instant of a valid motion the footprint is within res/2 of a checked pose: it keeps
// at least margin − res/2 from every obstacle, and the full margin at the checked poses.
// Poses within PlanningMap::free_radius of a checked one are valid at any heading, so they are
// skipped: the answer is that of checking every pose, in a fraction of the time in open space.
// The planner's OMPL motion validator is this same function, so a path it returns passes
// path_valid by construction; path_valid is still run on every result, as the last word.
// All poses in the grid frame (PlanningMap::to_grid).
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner {

// The pose at t ∈ [0, 1] of the straight motion a → b.
Pose2D interpolate(const Pose2D& a, const Pose2D& b, double t);

// The number of steps n above (at least 1).
int motion_steps(const PlanningMap& map, const Pose2D& a, const Pose2D& b);

// Whether the poses at t = 1/n … 1 are valid (a itself is not checked). On failure, if
// last_valid_t is given, it receives the largest checked t whose pose was valid (0 if none).
bool motion_valid(const PlanningMap& map, const Pose2D& a, const Pose2D& b,
                  double* last_valid_t = nullptr);

// Every pose of the path valid and every motion between consecutive poses valid. An empty path is
// not valid.
bool path_valid(const PlanningMap& map, const std::vector<Pose2D>& path);

// Length in x, y (m); the heading's turning is not counted.
double path_length(const std::vector<Pose2D>& path);

}  // namespace mavi::planner
