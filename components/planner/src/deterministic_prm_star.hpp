#pragma once
// PRM* (Karaman & Frazzoli, "Sampling-based algorithms for optimal motion planning", IJRR 2011)
// as OMPL implements it (k-nearest connections, k = e(1 + 1/d) log n), but solved on one thread.
// OMPL's PRM::solve grows the roadmap while a second thread looks for a solution, and switches
// between growing and expanding every few milliseconds of wall time (magic::ROADMAP_BUILD_TIME):
// the roadmap then depends on timing, and no seed makes it repeatable. Here the roadmap grows
// in batches of milestones, expanded (Kavraki et al. 1996 random bounces) once every third
// batch like OMPL's 2:1 time split, and the start–goal connection is checked after each batch;
// the termination condition decides, by count, when to stop. The intermediate-solution callback
// is told of every better path found between batches.
#include <ompl/geometric/planners/prm/PRMstar.h>

namespace mavi::planner::detail {

class DeterministicPrmStar : public ompl::geometric::PRMstar {
 public:
  explicit DeterministicPrmStar(const ompl::base::SpaceInformationPtr& si);
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
};

}  // namespace mavi::planner::detail
