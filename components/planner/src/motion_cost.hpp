#pragma once
// The objective's cost of one straight motion for the path relaxation, which works on poses: the
// formula of OMPL's objective (clearance_objective) — the SE(2) distance as OMPL's SE2 space
// measures it (x, y plus 0.5 × the turn, its default subspace weights) plus weight × ∫ cost ds
// along x, y. (The objective itself keeps OMPL's distance, which its heuristics also use.)
#include <cmath>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner::detail {

inline constexpr double kTurnWeight = 0.5;  // ompl::base::SE2StateSpace's weight on SO(2)

inline double se2_distance(const Pose2D& a, const Pose2D& b) {
  return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y)) +
         kTurnWeight * std::abs(std::remainder(b.yaw - a.yaw, 2 * M_PI));
}

inline double motion_cost(const PlanningMap& map, const Pose2D& a, const Pose2D& b, double weight) {
  const double length = se2_distance(a, b);
  return weight > 0 ? length + weight * map.cost_integral(a.x, a.y, b.x, b.y) : length;
}

}  // namespace mavi::planner::detail
