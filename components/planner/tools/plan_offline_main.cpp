// mavi_plan_offline --map <map.yaml> --start x,y,yaw --goal x,y,yaw
//                   [--planner rrtstar|informed_rrtstar|bitstar|prmstar] [--time S] [--seed N]
//                   [--png out.png]
//                   [--footprint L,W] [--margin M] [--turn-weight W] [--clearance-weight C]
//                   [--headings plan|steady]
//                   [--path-csv out.csv]
//
// --footprint, --margin, --turn-weight, --clearance-weight and --headings steady plan as
// mavi::Navigator does (its defaults); the defaults here are the planning core's (0.42 m square,
// 0.05 m, 0.5 m/rad, 1) and the planner's own headings. --path-csv writes the path, a pose
// "x y yaw" per line. The line before last gives the
// path's turning and the footprint's least clearance along it.
//
// Plans once on a map_server map with the planning core's defaults (planner.hpp), computes the
// grid reference (grid_reference.hpp) and prints last
//   status=<ok|start_in_collision|goal_in_collision|no_path|invalid_input> length_m=<x>
//   reference_length_m=<x> time_ms=<x>
// (a length with no path is nan; time_ms is the planning call's, the reference's is on the line
// before). --png draws the map, the inflation and both paths (plan_png.hpp). Poses are in the
// map frame, yaw in radians. Defaults: rrtstar, 1 s, seed 1.
// Exit status: 0 ok, 1 any other planning status or an unreadable map, 2 a bad command line.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "mavi/cli/cli.hpp"
#include "mavi/mapping/map_io.hpp"
#include "mavi/planner/grid_reference.hpp"
#include "mavi/planner/path_check.hpp"
#include "mavi/planner/planner.hpp"
#include "mavi/planner/steady_headings.hpp"
#include "plan_png.hpp"

namespace {

bool parse_number(std::string_view text, double& out) {
  const std::optional<double> v = mavi::cli::parse_number<double>(text);
  if (v) out = *v;
  return v.has_value();
}

// "x,y,yaw": a pose in the map frame (m, m, rad).
bool parse_pose(const std::string& text, mavi::Pose2D& pose) {
  const std::size_t a = text.find(','), b = a == std::string::npos ? a : text.find(',', a + 1);
  if (b == std::string::npos || text.find(',', b + 1) != std::string::npos) return false;
  return parse_number(text.substr(0, a), pose.x) &&
         parse_number(text.substr(a + 1, b - a - 1), pose.y) &&
         parse_number(text.substr(b + 1), pose.yaw);
}

// "L,W": the footprint's length and width, each in (0, 10) m.
bool parse_footprint(const std::string& text, double& length, double& width) {
  const std::size_t comma = text.find(',');
  return comma != std::string::npos && parse_number(text.substr(0, comma), length) &&
         parse_number(text.substr(comma + 1), width) && length > 0 && length < 10 && width > 0 &&
         width < 10;
}

// A CLI11 check of a text by `accept`, else "'<text>' is not <what>".
CLI::Validator text_check(std::function<bool(const std::string&)> accept, std::string what) {
  return CLI::Validator(
      [accept = std::move(accept), what = std::move(what)](std::string& text) -> std::string {
        return accept(text) ? "" : "'" + text + "' is not " + what;
      },
      "");
}

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  std::string map_file, png, path_csv, start, goal, footprint, headings = "plan";
  mavi::planner::PlanRequest request;
  mavi::planner::PlanningMapParams map_params;
  mavi::planner::PlannerParams planner_params;
  CLI::App app(
      "Plans once on a map_server map, computes the grid reference and prints, last, status=<ok|"
      "start_in_collision|goal_in_collision|no_path|invalid_input> length_m reference_length_m "
      "time_ms. Poses are in the map frame, yaw in radians. --footprint, --margin, --turn-weight, "
      "--clearance-weight and --headings steady plan as mavi::Navigator does; the defaults here "
      "are the planning core's. Exit status: 0 ok, 1 any other planning status or an unreadable "
      "map, 2 a bad command line.",
      "mavi_plan_offline");
  const auto pose_check = text_check(
      [](const std::string& t) {
        mavi::Pose2D p;
        return parse_pose(t, p);
      },
      "x,y,yaw (m, m, rad)");
  app.add_option("--map", map_file, "the map_server map (.yaml)")->required();
  app.add_option("--start", start, "the start pose")
      ->required()
      ->type_name("X,Y,YAW")
      ->check(pose_check);
  app.add_option("--goal", goal, "the goal pose")
      ->required()
      ->type_name("X,Y,YAW")
      ->check(pose_check);
  app.add_option("--planner", request.planner, "rrtstar|informed_rrtstar|bitstar|prmstar")
      ->capture_default_str()
      ->check(text_check(mavi::planner::is_known_planner,
                         "a planner (rrtstar, informed_rrtstar, bitstar, prmstar)"));
  mavi::cli::add_number(app, "--time", request.time_budget_s, Interval::above(0),
                        "the planning's time budget, s");
  mavi::cli::add_number(app, "--seed", request.seed, Interval::any(), "the planner's seed");
  app.add_option("--png", png, "draw the map, the inflation and both paths here");
  app.add_option("--footprint", footprint, "the footprint's length and width, m, each in (0, 10)")
      ->type_name("L,W")
      ->check(text_check(
          [](const std::string& t) {
            double l = 0, w = 0;
            return parse_footprint(t, l, w);
          },
          "length,width in m (each in (0, 10))"));
  mavi::cli::add_number(app, "--margin", map_params.footprint.margin_m, Interval::right_open(0, 5),
                        "the footprint's safety margin, m");
  mavi::cli::add_number(app, "--turn-weight", planner_params.turn_weight, Interval::open(0, 100),
                        "m of length a radian of turning counts as");
  mavi::cli::add_number(app, "--clearance-weight", planner_params.clearance_weight,
                        Interval::right_open(0, 1000), "the weight of the clearance cost");
  app.add_option("--headings", headings, "plan: the planner's headings; steady: as the navigator")
      ->capture_default_str()
      ->check(CLI::IsMember({"plan", "steady"}));
  app.add_option("--path-csv", path_csv, "write the path here, a pose \"x y yaw\" per line");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  parse_pose(start, request.start);  // all checked by the parser
  parse_pose(goal, request.goal);
  if (!footprint.empty())
    parse_footprint(footprint, map_params.footprint.length_m, map_params.footprint.width_m);
  const bool steady = headings == "steady";

  mavi::mapping::OccupancyGrid grid;
  try {
    grid = mavi::mapping::load_map(map_file);
  } catch (const std::exception& e) {
    std::cerr << "mavi_plan_offline: " << e.what() << "\n";
    return 1;
  }
  const mavi::planner::PlanningMap map(grid, map_params);
  mavi::planner::PlanResult result = mavi::planner::plan(map, request, planner_params);
  if (steady && result.status == mavi::planner::PlanStatus::kOk)
    result.path = mavi::planner::steady_headings(map, result.path,
                                                 {.turn_weight = planner_params.turn_weight});
  const mavi::planner::ReferenceResult reference =
      mavi::planner::grid_reference(map, request.start, request.goal);

  std::printf("map=%s cells=%dx%d resolution=%g planner=%s seed=%llu budget_s=%g\n",
              map_file.c_str(), grid.width, grid.height, grid.resolution, request.planner.c_str(),
              static_cast<unsigned long long>(request.seed), request.time_budget_s);
  std::printf(
      "message=\"%s\" poses=%zu planner_ms=%.1f simplify_ms=%.1f reference_ms=%.1f "
      "reference_expanded=%zu\n",
      result.message.c_str(), result.path.size(), result.planner_ms, result.simplify_ms,
      reference.ms, reference.expanded);
  if (!result.path.empty()) {
    double turn = 0, least = INFINITY;
    mavi::Pose2D where;
    for (std::size_t i = 0; i < result.path.size(); ++i) {
      if (i > 0) turn += std::abs(mavi::wrap_angle(result.path[i].yaw - result.path[i - 1].yaw));
      const double c = mavi::planner::footprint_clearance(map, map.to_grid(result.path[i]));
      if (c < least) least = c, where = result.path[i];
    }
    std::printf("headings=%s turn_rad=%.2f least_clearance_m=%.3f at=%.2f,%.2f,%.2f\n",
                steady ? "steady" : "plan", turn, least, where.x, where.y, where.yaw);
  }
  if (!path_csv.empty()) {
    FILE* f = std::fopen(path_csv.c_str(), "w");
    if (!f) std::cerr << "mavi_plan_offline: could not write " << path_csv << "\n";
    for (const auto& p : result.path)
      if (f) std::fprintf(f, "%.4f %.4f %.4f\n", p.x, p.y, p.yaw);
    if (f) std::fclose(f);
  }
  if (!png.empty() && !mavi::planner::write_plan_png(png, grid, map, result.path, reference.path,
                                                     request.start, request.goal))
    std::cerr << "mavi_plan_offline: could not write " << png << "\n";
  const bool ok = result.status == mavi::planner::PlanStatus::kOk;
  std::printf("status=%s length_m=%.3f reference_length_m=%.3f time_ms=%.1f\n",
              mavi::planner::to_string(result.status), ok ? result.length_m : NAN,
              reference.found ? reference.length_m : NAN, result.planning_ms);
  return ok ? 0 : 1;
}
