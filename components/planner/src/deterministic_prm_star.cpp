#include "deterministic_prm_star.hpp"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

namespace mavi::planner::detail {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
constexpr unsigned kBatch = 50;  // milestones between two looks for a solution
}

DeterministicPrmStar::DeterministicPrmStar(const ob::SpaceInformationPtr& si) : og::PRMstar(si) {
  setName("PRMstar");
}

ob::PlannerStatus DeterministicPrmStar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (!goal) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  while (const ob::State* st = pis_.nextStart())
    startM_.push_back(addMilestone(si_->cloneState(st)));
  if (startM_.empty()) return ob::PlannerStatus::INVALID_START;
  if (goalM_.empty()) {
    if (const ob::State* st = pis_.nextGoal(ptc))
      goalM_.push_back(addMilestone(si_->cloneState(st)));
  }
  if (goalM_.empty()) return ob::PlannerStatus::INVALID_GOAL;

  ob::PathPtr best;
  ob::Cost best_cost = opt_->infiniteCost();
  const auto look = [&] {
    if (!sameComponent(startM_.front(), goalM_.front())) return;
    ob::PathPtr path = constructSolution(startM_.front(), goalM_.front());
    if (!path) return;
    const ob::Cost cost = path->cost(opt_);
    if (!opt_->isCostBetterThan(cost, best_cost)) return;
    best = path;
    best_cost = cost;
    if (const auto& report = pdef_->getIntermediateSolutionCallback()) {
      const auto& states = static_cast<og::PathGeometric&>(*path).getStates();
      report(this, std::vector<const ob::State*>(states.begin(), states.end()), cost);
    }
  };
  for (unsigned batch = 0; !ptc; ++batch) {
    // A batch ends at kBatch more milestones, or after 4·kBatch looks at the condition should
    // the roadmap fail to grow (a bounce that goes nowhere adds nothing).
    const std::size_t target = boost::num_vertices(g_) + kBatch;
    unsigned looks = 0;
    const ob::PlannerTerminationCondition until_batch(
        [&] { return ptc() || boost::num_vertices(g_) >= target || ++looks > 4 * kBatch; });
    if (batch % 3 == 2)
      expandRoadmap(until_batch);
    else
      growRoadmap(until_batch);
    look();
  }
  if (!best) return ob::PlannerStatus::TIMEOUT;
  ob::PlannerSolution solution(best);
  solution.setPlannerName(getName());
  pdef_->addSolutionPath(solution);
  return ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace mavi::planner::detail
