#pragma once
// Planning for the holonomic base with OMPL: one request, one typed result.
//
// plan() checks the request (finite poses and budget, a known planner, both poses on the map,
// sensible PlannerParams), the start and the goal (PlanningMap::valid; a goal whose cell is
// unknown counts as in collision even when unknown cells are not obstacles), then whether the
// two can be connected at all (PlanningMap::may_connect: if not, kNoPath at once — no budget is
// spent proving it), then runs the chosen OMPL planner in SE(2) on the grid frame:
//   rrtstar           RRT* (Karaman & Frazzoli, IJRR 2011)
//   informed_rrtstar  Informed RRT* (Gammell, Srinivasa & Barfoot, IROS 2014)
//   bitstar           BIT* (Gammell, Srinivasa & Barfoot, ICRA 2015)
//   prmstar           PRM* (Karaman & Frazzoli 2011), grown single-threaded
//   (deterministic_prm_star)
// with the objective path length + weight × ∫ cost ds (clearance_objective), motions checked as
// path_check.hpp does, and samples favouring a coarse route (guide_route.hpp, guided_sampler).
// Then it simplifies the path by counts (OMPL's PathSimplifier: vertex reduction, shortcuts),
// relaxes it against the cost and evens out its headings (path_relaxation.hpp), smooths it
// (PathSimplifier::smoothBSpline) — each step keeps the path valid — and checks the result with
// path_valid; should it fail, the less processed path is tried, and a path that fails is never
// returned as kOk.
//
// The guide. In a building, sampling-based planners spend most of their time finding the doors:
// on the benchmark floor (50 m × 50 m, ≥ 40 m apart), with uniform samples, RRT* took a median
// 0.27 s and came 22 % over the reference at p95, and BIT* failed half the runs within 1 s
// (with the guide: 0.13 s and 3 %, 0.03 s and 3 %). An 8-connected A* over 0.2 m blocks finds the
// sequence of rooms in a few milliseconds; half the samples are then drawn near that route, and
// the planners find and optimise the path through it. guide_probability = 0 turns it off.
//
// When the planner stops. Running a wall-clock budget out would make the result depend on the
// machine's load; instead the planner counts its looks at the termination condition (once per
// iteration for RRT*, Informed RRT* and BIT*, once per sampling attempt for PRM*), and once the
// first solution is found at look N goes on for max(min_extra_iterations,
// extra_iterations_factor · N) more and stops — a count, so the same request gives the same path.
// time_budget_s is the hard limit above that (the simplification, bounded by counts, comes on
// top): no solution within it is kNoPath; a solution cut short by it is returned (kOk) with
// `budget_cut` set, and only such a result may differ between two runs of one request.
//
// Seeding. OMPL draws every RNG's seed from one process-wide generator, which RNG::setSeed
// re-seeds (after the first RNG it also logs "Random number generation already started": it can
// no longer affect the RNGs that exist). plan() re-seeds it with the request's seed and then
// creates every OMPL object of the run, all under one process-wide mutex, with OMPL's messages
// below warnings (and that one) filtered out meanwhile. So the run's RNGs are a function of the
// seed alone; plans run one at a time per process, and other OMPL users in the same process must
// not create RNGs concurrently (nothing else in MAVI uses OMPL).
//
// Poses outside the map are kInvalidInput (the map does not say what is there). Path poses are
// in the map frame; length_m is the length in x, y.
#include <cstdint>
#include <string>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner {

enum class PlanStatus { kOk, kStartInCollision, kGoalInCollision, kNoPath, kInvalidInput };

// "ok", "start_in_collision", "goal_in_collision", "no_path", "invalid_input".
const char* to_string(PlanStatus status);

struct PlanRequest {
  Pose2D start, goal;               // map frame
  std::string planner = "rrtstar";  // rrtstar | informed_rrtstar | bitstar | prmstar
  double time_budget_s = 1.0;       // hard limit, > 0
  std::uint64_t seed = 1;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::vector<Pose2D> path;  // start … goal, map frame; empty unless kOk
  double length_m = 0;
  double planning_ms = 0;        // the whole call
  std::string message;           // why, for anything but kOk; what was done otherwise
  bool budget_cut = false;       // the time budget, not the iteration count, ended planning
  double planner_ms = 0;         // of which OMPL's solve
  double simplify_ms = 0;        // and the simplification
  std::uint64_t iterations = 0;  // the planner's iterations (termination-condition looks)
  std::uint64_t first_solution_iteration = 0;  // 0: none
};

// Tuning; the defaults are what the benchmark (mavi_bench_planner) was measured with.
struct PlannerParams {
  double clearance_weight = 1.0;  // objective: length + this × ∫ cost ds
  double turn_weight = 0.5;  // m of length a radian of turning counts as (OMPL's SE(2) default)
  double range_m = 5.0;      // RRT*, Informed RRT*: the longest extension
  double goal_bias = 0.05;   // RRT*, Informed RRT*
  unsigned bitstar_samples_per_batch = 400;
  double extra_iterations_factor =
      0.75;  // after the first solution at look N: max(min_extra, this · N) more
  unsigned min_extra_iterations = 200;
  double guide_probability =
      0.5;                      // share of samples near the guide route (guide_route.hpp); 0: none
  double guide_spread_m = 1.0;  // their Gaussian offset from it
  double guide_block_m = 0.2;   // the route's block size
  bool simplify = true;
  unsigned simplify_passes = 5;      // at most; a pass that changes nothing ends it
  unsigned shortcut_attempts = 200;  // per pass
};

bool is_known_planner(const std::string& name);

PlanResult plan(const PlanningMap& map, const PlanRequest& request,
                const PlannerParams& params = {});

}  // namespace mavi::planner
