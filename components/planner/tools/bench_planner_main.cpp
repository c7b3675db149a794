// mavi_bench_planner [--map <map.yaml>] [--floor-seed N] [--runs N] [--time S] [--planners a,b,...]
//                    [--write-map <out.yaml>] [--pairs 1] [--weight W] [--range M] [--extra F]
//                    [--min-extra N] [--batch N] [--shortcuts N] [--guide P] [--spread M]
//
// The planner's benchmark (issue 9's targets): on a 50 m × 50 m office floor at 0.05 m
// (floor_plan::office_floor, seeded; or the map given), `runs` start–goal pairs at least 40 m
// apart (both footprints valid at random headings, a reference path between them), each planned
// once per planner with the run's own seed. Prints the floor and the reference first, then per
// planner:
//   planner=<name> runs=<n> ok=<n> median_ms=<x> p95_ms=<x> length_ratio_median=<x>
//   length_ratio_p95=<x>
// with the times of every run (a failed one counts with the time it took) and the ratios
// (OMPL length / reference length, grid_reference.hpp) of the successful ones. The planning map
// is built once, as the planner component builds it once per map, outside the timings.
// --write-map saves the floor as a map_server map (for mavi_plan_offline); --pairs prints each
// pair, its reference length and every planner's result (for a look at single runs). The last
// options override PlannerParams (planner.hpp) for tuning: clearance_weight, range_m,
// extra_iterations_factor, min_extra_iterations, bitstar_samples_per_batch, shortcut_attempts,
// guide_probability, guide_spread_m.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "floor_plan.hpp"
#include "mavi/cli/cli.hpp"
#include "mavi/mapping/map_io.hpp"
#include "mavi/planner/grid_reference.hpp"
#include "mavi/planner/planner.hpp"

namespace {

using mavi::Pose2D;

// Nearest-rank percentile of a non-empty sample.
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t rank = std::size_t(std::ceil(p / 100.0 * double(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

double median(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  const std::size_t n = s.size();
  return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

struct Pair {
  Pose2D start, goal;
  double reference_m;
};

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  std::string map_file, write_map;
  mavi::planner::PlannerParams params;
  std::uint64_t floor_seed = 7;
  int runs = 50;
  double budget = 1.0;
  std::string planner_list = "rrtstar,informed_rrtstar,bitstar,prmstar";
  CLI::App app(
      "The planner's benchmark: on a 50 m x 50 m office floor at 0.05 m (seeded; or the map "
      "given), `runs` start-goal pairs at least 40 m apart, each planned once per planner; prints "
      "per planner: planner=<name> runs ok median_ms p95_ms length_ratio_median length_ratio_p95 "
      "(OMPL length / grid reference length). The last options override PlannerParams "
      "(planner.hpp) for tuning.",
      "mavi_bench_planner");
  app.add_option("--map", map_file, "a map_server map instead of the office floor");
  mavi::cli::add_number(app, "--floor-seed", floor_seed, Interval::any(),
                        "the office floor's seed (and the pairs')");
  mavi::cli::add_number(app, "--runs", runs, Interval::closed(1, 100000), "start-goal pairs");
  mavi::cli::add_number(app, "--time", budget, Interval::above(0), "each plan's time budget, s");
  app.add_option("--planners", planner_list, "the planners to run, comma-separated")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            std::stringstream list(text);
            for (std::string name; std::getline(list, name, ',');)
              if (!mavi::planner::is_known_planner(name))
                return "'" + name +
                       "' is not a planner (rrtstar, informed_rrtstar, bitstar, prmstar)";
            return "";
          },
          ""));
  app.add_option("--write-map", write_map, "save the floor as a map_server map (.yaml)");
  int pairs_flag = 0;  // a value, not a flag, as it always was: `--pairs 1`
  mavi::cli::add_number(app, "--pairs", pairs_flag, Interval::closed(0, 1),
                        "1: print each pair and every planner's result on it");
  mavi::cli::add_number(app, "--weight", params.clearance_weight, Interval::at_least(0),
                        "clearance_weight");
  mavi::cli::add_number(app, "--range", params.range_m, Interval::above(0), "range_m, m");
  mavi::cli::add_number(app, "--extra", params.extra_iterations_factor, Interval::at_least(0),
                        "extra_iterations_factor");
  mavi::cli::add_number(app, "--min-extra", params.min_extra_iterations, Interval::any(),
                        "min_extra_iterations");
  mavi::cli::add_number(app, "--batch", params.bitstar_samples_per_batch, Interval::at_least(1),
                        "bitstar_samples_per_batch");
  mavi::cli::add_number(app, "--shortcuts", params.shortcut_attempts, Interval::any(),
                        "shortcut_attempts");
  mavi::cli::add_number(app, "--guide", params.guide_probability, Interval::closed(0, 1),
                        "guide_probability");
  mavi::cli::add_number(app, "--spread", params.guide_spread_m, Interval::above(0),
                        "guide_spread_m, m");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  const bool print_pairs = pairs_flag == 1;
  std::vector<std::string> planners;
  std::stringstream list(planner_list);
  for (std::string name; std::getline(list, name, ',');) planners.push_back(name);

  mavi::mapping::OccupancyGrid grid;
  try {
    grid = map_file.empty() ? mavi::planner::floor_plan::office_floor(floor_seed)
                            : mavi::mapping::load_map(map_file);
  } catch (const std::exception& e) {
    std::cerr << "mavi_bench_planner: " << e.what() << "\n";
    return 1;
  }
  if (!write_map.empty()) {
    try {
      mavi::mapping::save_map(grid, write_map);
    } catch (const std::exception& e) {
      std::cerr << "mavi_bench_planner: " << e.what() << "\n";
      return 1;
    }
  }
  const auto t_map = std::chrono::steady_clock::now();
  const mavi::planner::PlanningMap map(grid);
  const double map_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_map).count();
  std::printf("map=%s cells=%dx%d resolution=%g planning_map_ms=%.1f\n",
              map_file.empty() ? ("office_floor(" + std::to_string(floor_seed) + ")").c_str()
                               : map_file.c_str(),
              grid.width, grid.height, grid.resolution, map_ms);

  // The pairs: uniform positions and headings, kept if valid, >= 40 m apart and joined by a
  // reference.
  std::mt19937_64 rng(floor_seed * 1000003 + 17);
  const auto uniform = [&](double a, double b) {
    return a + (b - a) * double(rng() >> 11) * 0x1.0p-53;
  };
  const auto random_pose = [&] {
    for (;;) {
      const Pose2D g{uniform(0, map.size_x()), uniform(0, map.size_y()), uniform(-M_PI, M_PI)};
      if (map.valid(g.x, g.y, g.yaw)) return map.to_map(g);
    }
  };
  std::vector<Pair> pairs;
  std::vector<double> reference_ms;
  for (int attempts = 0; int(pairs.size()) < runs && attempts < 100000; ++attempts) {
    const Pose2D a = random_pose(), b = random_pose();
    if (std::hypot(a.x - b.x, a.y - b.y) < 40.0) continue;
    const mavi::planner::ReferenceResult ref = mavi::planner::grid_reference(map, a, b);
    if (!ref.found) continue;
    pairs.push_back({a, b, ref.length_m});
    reference_ms.push_back(ref.ms);
  }
  if (int(pairs.size()) < runs) {
    std::cerr << "mavi_bench_planner: found only " << pairs.size()
              << " start-goal pairs >= 40 m apart\n";
    return 1;
  }
  std::vector<double> reference_lengths;
  for (const Pair& p : pairs) reference_lengths.push_back(p.reference_m);
  std::printf(
      "reference runs=%d median_ms=%.1f p95_ms=%.1f length_median_m=%.2f length_min_m=%.2f\n", runs,
      median(reference_ms), percentile(reference_ms, 95), median(reference_lengths),
      *std::min_element(reference_lengths.begin(), reference_lengths.end()));
  std::fflush(stdout);

  for (const std::string& name : planners) {
    std::vector<double> times, ratios;
    int ok = 0, cut = 0;
    for (int i = 0; i < runs; ++i) {
      mavi::planner::PlanRequest request;
      request.start = pairs[i].start;
      request.goal = pairs[i].goal;
      request.planner = name;
      request.time_budget_s = budget;
      request.seed = std::uint64_t(i) + 1;
      const mavi::planner::PlanResult r = mavi::planner::plan(map, request, params);
      times.push_back(r.planning_ms);
      cut += r.budget_cut;
      if (r.status == mavi::planner::PlanStatus::kOk) {
        ++ok;
        ratios.push_back(r.length_m / pairs[i].reference_m);
      }
      if (print_pairs)
        std::printf(
            "  %s run=%d start=%.2f,%.2f,%.2f goal=%.2f,%.2f,%.2f reference_m=%.2f status=%s "
            "length_m=%.2f ratio=%.3f "
            "time_ms=%.1f solve_ms=%.1f simplify_ms=%.1f iterations=%llu first=%llu%s\n",
            name.c_str(), i, pairs[i].start.x, pairs[i].start.y, pairs[i].start.yaw,
            pairs[i].goal.x, pairs[i].goal.y, pairs[i].goal.yaw, pairs[i].reference_m,
            mavi::planner::to_string(r.status), r.length_m, r.length_m / pairs[i].reference_m,
            r.planning_ms, r.planner_ms, r.simplify_ms, (unsigned long long)r.iterations,
            (unsigned long long)r.first_solution_iteration, r.budget_cut ? " budget_cut" : "");
    }
    std::printf(
        "planner=%s runs=%d ok=%d median_ms=%.1f p95_ms=%.1f length_ratio_median=%.3f "
        "length_ratio_p95=%.3f\n",
        name.c_str(), runs, ok, median(times), percentile(times, 95), median(ratios),
        percentile(ratios, 95));
    std::fprintf(stderr, "  %s: %d of %d runs stopped by the %.2f s budget\n", name.c_str(), cut,
                 runs, budget);
    std::fflush(stdout);
  }
  return 0;
}
