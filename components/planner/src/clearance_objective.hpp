#pragma once
// The planner's objective: the SE(2) path length (x, y plus OMPL's 0.5 weight on turning) plus
// weight × ∫ cost ds, the planning map's near-obstacle cost integrated along x, y. A path-length
// objective underneath, so that the informed planners keep their ellipsoidal sampler and their
// heuristics: the cost only adds to the length, so the length stays an admissible estimate
// (Informed RRT*'s informed set and BIT*'s heuristics remain lower bounds, merely less tight).
#include <memory>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include "guided_sampler.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner::detail {

class ClearanceObjective : public ompl::base::PathLengthOptimizationObjective {
 public:
  ClearanceObjective(const ompl::base::SpaceInformationPtr& si, const PlanningMap& map,
                     double weight);
  ompl::base::Cost motionCost(const ompl::base::State* s1,
                              const ompl::base::State* s2) const override;
  // The length alone: the cheapest a motion between the two could be.
  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1,
                                       const ompl::base::State* s2) const override;
  // The path-length informed sampler, wrapped in the guided one when a guide is set.
  ompl::base::InformedSamplerPtr allocInformedStateSampler(
      const ompl::base::ProblemDefinitionPtr& problem, unsigned int max_calls) const override;
  void set_guide(std::shared_ptr<const Guide> guide) { guide_ = std::move(guide); }

 private:
  std::shared_ptr<const Guide> guide_;
  const PlanningMap& map_;
  double weight_;
};

}  // namespace mavi::planner::detail
