#pragma once
// Headings for a planned path: the base turns little, and in tight places takes the heading that
// keeps it furthest from the walls.
//
// In SE(2) the heading is free for a holonomic base, and the sampling planners leave it wherever
// their samples put it: a 5 m path may turn the base three quarters round, or carry it skewed
// through a door where a square-on heading would leave it 5 cm more on each side. So the plan's
// positions are kept (resampled every 5 cm) and the headings chosen anew, by dynamic programming
// over 72 headings (5° apart) at every position, minimising
//   Σ turn_weight · |Δyaw|  +  clearance_weight · cost(g) · Δs
// where g is the footprint's clearance at that heading (the least, over points every ~6 cm round
// the rectangle, of PlanningMap::clearance) and cost(g) = (g_pref − g) / (g − m + 0.01) below the
// planning map's preferred_gap g_pref, 0 beyond it, with m the margin: a barrier that grows
// without bound towards the margin, so that a few centimetres more in a door are worth a turn and
// open space costs nothing (the planning map's own, bounded cost lets the headings skew the
// base through a door to save a quarter turn). Every pose must be valid, every motion between
// neighbours too (path_check.hpp), and the heading may change by at most one step (5°) per 5 cm.
// The first pose keeps the base's heading; at the goal the base turns on the spot to the goal's
// heading, so the spot turn must be valid, and it counts in the turning. The result is checked with
// path_valid; if no such headings exist, or the check fails, the plan's own headings are kept (the
// planner found them valid).
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner {

struct HeadingParams {
  double turn_weight = 1.0;       // m per radian of turning
  double clearance_weight = 1.0;  // m per metre driven where the cost of the gap is 1
};

// The footprint's clearance at a grid-frame pose (PlanningMap::to_grid): the least clearance of
// points every ~6 cm along the rectangle's sides (a valid pose has no obstacle inside it), m.
double footprint_clearance(const PlanningMap& map, const Pose2D& in_grid);

// `path` in the map frame, from the start (whose heading is the base's) to the goal.
std::vector<Pose2D> steady_headings(const PlanningMap& map, const std::vector<Pose2D>& path,
                                    const HeadingParams& params = {});

}  // namespace mavi::planner
