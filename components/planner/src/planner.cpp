#include "mavi/planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "clearance_objective.hpp"
#include "deterministic_prm_star.hpp"
#include "footprint_checkers.hpp"
#include "guided_sampler.hpp"
#include "mavi/planner/guide_route.hpp"
#include "mavi/planner/path_check.hpp"
#include "ompl_run_scope.hpp"
#include "path_relaxation.hpp"

namespace mavi::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartInCollision:
      return "start_in_collision";
    case PlanStatus::kGoalInCollision:
      return "goal_in_collision";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
  }
  return "invalid_input";
}

bool is_known_planner(const std::string& name) {
  return name == "rrtstar" || name == "informed_rrtstar" || name == "bitstar" || name == "prmstar";
}

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

// Empty if the parameters make sense, else what is wrong.
std::string check(const PlannerParams& p) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!std::isfinite(p.clearance_weight) || p.clearance_weight < 0)
    return "clearance_weight must be finite and >= 0";
  if (!std::isfinite(p.turn_weight) || p.turn_weight <= 0)
    return "turn_weight must be finite and > 0";
  if (!positive(p.range_m)) return "range_m must be finite and > 0";
  if (!(p.goal_bias >= 0 && p.goal_bias <= 1)) return "goal_bias must be in [0, 1]";
  if (p.bitstar_samples_per_batch == 0) return "bitstar_samples_per_batch must be > 0";
  if (!std::isfinite(p.extra_iterations_factor) || p.extra_iterations_factor < 0)
    return "extra_iterations_factor must be >= 0";
  if (!(p.guide_probability >= 0 && p.guide_probability <= 1))
    return "guide_probability must be in [0, 1]";
  if (!positive(p.guide_spread_m) || !positive(p.guide_block_m))
    return "guide_spread_m and guide_block_m must be > 0";
  return {};
}

std::string where(const Pose2D& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p.x, p.y, p.yaw);
  return text;
}

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si,
                            const PlannerParams& params) {
  if (name == "rrtstar" || name == "informed_rrtstar") {
    std::shared_ptr<og::RRTstar> p = name == "rrtstar" ? std::make_shared<og::RRTstar>(si)
                                                       : std::make_shared<og::InformedRRTstar>(si);
    p->setRange(params.range_m);
    p->setGoalBias(params.goal_bias);
    // The r-disc neighbourhood, which OMPL caps at the range; its k-nearest one is not capped, and
    // in a sparse tree reaches through rooms and walls (13 m on average on the benchmark floor),
    // each neighbour an integral of the cost and a collision check.
    p->setKNearest(false);
    return p;
  }
  if (name == "bitstar") {
    auto p = std::make_shared<og::BITstar>(si, "kBITstar");  // OMPL's name for its k-nearest form
    p->setSamplesPerBatch(params.bitstar_samples_per_batch);
    return p;
  }
  return std::make_shared<detail::DeterministicPrmStar>(si);
}

std::vector<Pose2D> to_poses(og::PathGeometric& path) {  // getStates() is not const in OMPL 1.5
  std::vector<Pose2D> poses;
  poses.reserve(path.getStateCount());
  for (const ob::State* s : path.getStates()) poses.push_back(detail::to_pose(s));
  return poses;
}

// OMPL's simplify(), but by counts rather than time (repeatable): vertex reduction and shortcuts
// until a pass changes nothing; then the relaxation against the cost (path_relaxation.hpp),
// which shortcuts cannot do, and OMPL's B-spline smoothing. Each step only accepts valid motions,
// and the shortcuts only cheaper ones (the simplifier is given the objective). Not
// PathSimplifier::perturbPath: in OMPL 1.5 it extrapolates past its sample, which can leave an
// SO(2) angle out of bounds and trip an assertion. Returns {smoothed, relaxed}.
std::vector<std::vector<Pose2D>> simplified(const PlanningMap& map,
                                            const ob::SpaceInformationPtr& si,
                                            const ob::ProblemDefinitionPtr& pdef,
                                            const ob::OptimizationObjectivePtr& objective,
                                            og::PathGeometric path, const PlannerParams& params) {
  og::PathSimplifier simplifier(si, pdef->getGoal(), objective);
  for (unsigned pass = 0; pass < params.simplify_passes; ++pass) {
    bool changed = simplifier.reduceVertices(path);
    changed |=
        simplifier.shortcutPath(path, params.shortcut_attempts, params.shortcut_attempts / 2);
    changed |= simplifier.collapseCloseVertices(path);
    if (!changed) break;
  }
  std::vector<Pose2D> relaxed = to_poses(path);
  detail::relax_path(map, relaxed, params.clearance_weight);
  og::PathGeometric smooth(si);
  ob::ScopedState<ob::SE2StateSpace> state(si->getStateSpace());
  for (const Pose2D& p : relaxed) {
    detail::set_state(state.get(), p);
    smooth.append(state.get());
  }
  simplifier.smoothBSpline(smooth, 3);
  return {to_poses(smooth), std::move(relaxed)};
}

}  // namespace

PlanResult plan(const PlanningMap& map, const PlanRequest& request, const PlannerParams& params) {
  const auto t0 = Clock::now();
  PlanResult result;
  const auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    if (status != PlanStatus::kOk) result.path.clear(), result.length_m = 0;
    result.planning_ms = ms_since(t0);
    return result;
  };

  if (!finite(request.start) || !finite(request.goal))
    return finish(PlanStatus::kInvalidInput, "start or goal is not finite");
  if (!std::isfinite(request.time_budget_s) || request.time_budget_s <= 0)
    return finish(PlanStatus::kInvalidInput, "the time budget must be finite and > 0");
  if (const std::string wrong = check(params); !wrong.empty())
    return finish(PlanStatus::kInvalidInput, "planner parameters: " + wrong);
  if (!is_known_planner(request.planner))
    return finish(PlanStatus::kInvalidInput, "unknown planner '" + request.planner +
                                                 "' (rrtstar, informed_rrtstar, bitstar, prmstar)");
  const Pose2D start = map.to_grid(request.start), goal = map.to_grid(request.goal);
  if (!map.contains(start.x, start.y))
    return finish(PlanStatus::kInvalidInput,
                  "the start " + where(request.start) + " is outside the map");
  if (!map.contains(goal.x, goal.y))
    return finish(PlanStatus::kInvalidInput,
                  "the goal " + where(request.goal) + " is outside the map");
  if (!map.valid(start.x, start.y, start.yaw))
    return finish(PlanStatus::kStartInCollision, "the footprint at the start " +
                                                     where(request.start) +
                                                     " is closer than the margin to an obstacle");
  const double res = map.resolution();
  if (map.unknown(std::min(int(goal.x / res), map.width() - 1),
                  std::min(int(goal.y / res), map.height() - 1)))
    return finish(PlanStatus::kGoalInCollision,
                  "the goal " + where(request.goal) + " is in unknown space");
  if (!map.valid(goal.x, goal.y, goal.yaw))
    return finish(PlanStatus::kGoalInCollision, "the footprint at the goal " + where(request.goal) +
                                                    " is closer than the margin to an obstacle");
  if (std::hypot(goal.x - start.x, goal.y - start.y) < 1e-9 &&
      std::abs(std::remainder(goal.yaw - start.yaw, 2 * M_PI)) < 1e-9) {
    result.path = {request.start, request.goal};
    return finish(PlanStatus::kOk, "start and goal coincide");
  }
  if (!map.may_connect(start.x, start.y, goal.x, goal.y))
    return finish(PlanStatus::kNoPath, "start and goal lie in separate parts of the inflated map");

  detail::OmplRunScope ompl_scope(request.seed);  // before the first OMPL object of this run
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, 0), bounds.setHigh(0, map.size_x());
  bounds.setLow(1, 0), bounds.setHigh(1, map.size_y());
  space->setBounds(bounds);
  // The SE(2) distance is √(Δxy² ) + w·|Δyaw| (compound space): turning costs like w metres.
  space->setSubspaceWeight(1, params.turn_weight);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<detail::FootprintValidityChecker>(si, map));
  si->setMotionValidator(std::make_shared<detail::FootprintMotionValidator>(si, map));
  // The guide (guide_route.hpp): every sampler of this run favours it, RRT*'s and PRM*'s through
  // the space's sampler allocator, the informed ones through the objective.
  auto guide = std::make_shared<detail::Guide>();
  if (params.guide_probability > 0) {
    guide->route = guide_route(map, start.x, start.y, goal.x, goal.y, params.guide_block_m);
    guide->probability = params.guide_probability;
    guide->spread_m = params.guide_spread_m;
    space->setStateSamplerAllocator([guide](const ob::StateSpace* s) {
      return std::make_shared<detail::GuidedStateSampler>(s, guide);
    });
  }
  si->setup();

  ob::ScopedState<ob::SE2StateSpace> s(space), g(space);
  detail::set_state(s.get(), start);
  detail::set_state(g.get(), goal);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g);
  auto objective = std::make_shared<detail::ClearanceObjective>(si, map, params.clearance_weight);
  objective->set_guide(guide);
  pdef->setOptimizationObjective(objective);

  // The stop rule (planner.hpp): a count of termination-condition looks, which the planners take
  // once per iteration, deterministic given the seed.
  std::uint64_t looks = 0, first_solution_at = 0;
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
        if (first_solution_at == 0) first_solution_at = looks;
      });
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(request.time_budget_s));
  const ob::PlannerTerminationCondition ptc([&] {
    ++looks;
    if (first_solution_at != 0) {
      const double extra = std::max<double>(
          params.min_extra_iterations, params.extra_iterations_factor * double(first_solution_at));
      if (double(looks - first_solution_at) >= extra) return true;
    }
    if (Clock::now() >= deadline) return result.budget_cut = true;
    return false;
  });

  ob::PlannerPtr planner = make_planner(request.planner, si, params);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto t_solve = Clock::now();
  const ob::PlannerStatus solved = planner->solve(ptc);
  result.planner_ms = ms_since(t_solve);
  result.iterations = looks;
  result.first_solution_iteration = first_solution_at;
  if (solved != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution())
    return finish(PlanStatus::kNoPath,
                  "no path found within the time budget (" + std::string(solved.asString()) + ")");

  // The candidates, best first: simplified and smoothed, simplified and relaxed, as found. The
  // first that passes the final check is the result.
  og::PathGeometric found(static_cast<og::PathGeometric&>(*pdef->getSolutionPath()));
  std::vector<std::vector<Pose2D>> candidates;
  if (params.simplify) {
    const auto t_simplify = Clock::now();
    candidates = simplified(map, si, pdef, objective, found, params);
    result.simplify_ms = ms_since(t_simplify);
  }
  candidates.push_back(to_poses(found));
  std::string how = "planned with " + request.planner;
  std::vector<Pose2D> poses;
  for (std::size_t i = 0; i < candidates.size() && poses.empty(); ++i) {
    // The ends exactly as asked (the planners end within machine epsilon of the goal state).
    candidates[i].front() = start, candidates[i].back() = goal;
    if (path_valid(map, candidates[i]))
      poses = std::move(candidates[i]);
    else
      how += i + 1 < candidates.size() ? "; a simplified path failed the final check" : "";
  }
  if (poses.empty())
    return finish(PlanStatus::kNoPath,
                  "the planner's path failed the final check at map resolution");
  for (Pose2D& p : poses) p = map.to_map(p);
  result.path = std::move(poses);
  result.length_m = path_length(result.path);
  if (result.budget_cut) how += "; stopped by the time budget, not the iteration count";
  return finish(PlanStatus::kOk, how);
}

}  // namespace mavi::planner
