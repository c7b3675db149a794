#include "clearance_objective.hpp"

#include <ompl/base/SpaceInformation.h>

#include "footprint_checkers.hpp"

namespace mavi::planner::detail {

namespace ob = ompl::base;

ClearanceObjective::ClearanceObjective(const ob::SpaceInformationPtr& si, const PlanningMap& map,
                                       double weight)
    : ob::PathLengthOptimizationObjective(si), map_(map), weight_(weight) {
  setCostToGoHeuristic(&ob::goalRegionCostToGo);
}

ob::Cost ClearanceObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  const double length = si_->distance(s1, s2);
  if (weight_ <= 0) return ob::Cost(length);
  const Pose2D a = to_pose(s1), b = to_pose(s2);
  return ob::Cost(length + weight_ * map_.cost_integral(a.x, a.y, b.x, b.y));
}

ob::Cost ClearanceObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
  return ob::Cost(si_->distance(s1, s2));
}

}  // namespace mavi::planner::detail

namespace mavi::planner::detail {

ob::InformedSamplerPtr ClearanceObjective::allocInformedStateSampler(
    const ob::ProblemDefinitionPtr& problem, unsigned int max_calls) const {
  ob::InformedSamplerPtr informed =
      ob::PathLengthOptimizationObjective::allocInformedStateSampler(problem, max_calls);
  if (!guide_ || guide_->route.empty()) return informed;
  return std::make_shared<GuidedInformedSampler>(problem, max_calls, informed, guide_);
}

}  // namespace mavi::planner::detail
