#pragma once
// Headings for a planned path that turn the base as little as it must.
//
// In SE(2) the heading is free for a holonomic base, and the sampling planners leave it wherever
// their samples put it: a 5 m path may turn the base three quarters round. A base that turns
// sweeps its corners (and spins its camera for the user), so the plan's positions are kept and
// the heading is held, turned (the short way, 0.05 rad at a time) only where the held heading
// would not be valid, towards the plan's own heading there, which is; at the end the base turns
// to the goal's heading. The result is checked with path_valid; if it fails (the turn at the
// goal does not fit, say), the plan's own headings are kept.
#include <vector>

#include "mavi/planner/planning_map.hpp"
#include "mavi/planner/pose2d.hpp"

namespace mavi::planner {

// `path` in the map frame, from the start (whose heading is the base's) to the goal.
std::vector<Pose2D> steady_headings(const PlanningMap& map, const std::vector<Pose2D>& path);

}  // namespace mavi::planner
