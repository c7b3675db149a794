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
#include <iostream>
#include <string>

#include "mavi/mapping/map_io.hpp"
#include "mavi/planner/grid_reference.hpp"
#include "mavi/planner/path_check.hpp"
#include "mavi/planner/planner.hpp"
#include "mavi/planner/steady_headings.hpp"
#include "plan_png.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "mavi_plan_offline: " << why
            << "\nusage: mavi_plan_offline --map <map.yaml> --start x,y,yaw --goal x,y,yaw"
               " [--planner rrtstar|informed_rrtstar|bitstar|prmstar] [--time S] [--seed N] [--png "
               "out.png]"
               " [--footprint L,W] [--margin M] [--turn-weight W] [--clearance-weight C] "
               "[--headings plan|steady] [--path-csv out.csv]\n";
  return 2;
}

bool parse_number(const std::string& text, double& out) {
  std::size_t used = 0;
  try {
    out = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size();
}

bool parse_pose(const std::string& text, mavi::Pose2D& pose) {
  const std::size_t a = text.find(','), b = a == std::string::npos ? a : text.find(',', a + 1);
  if (b == std::string::npos || text.find(',', b + 1) != std::string::npos) return false;
  return parse_number(text.substr(0, a), pose.x) &&
         parse_number(text.substr(a + 1, b - a - 1), pose.y) &&
         parse_number(text.substr(b + 1), pose.yaw);
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_file, png;
  mavi::planner::PlanRequest request;
  mavi::planner::PlanningMapParams map_params;
  mavi::planner::PlannerParams planner_params;
  bool steady = false;
  std::string path_csv;
  bool have_start = false, have_goal = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage("option " + arg + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    if (arg == "--map") {
      map_file = value;
    } else if (arg == "--start") {
      if (!parse_pose(value, request.start))
        return usage("--start wants x,y,yaw, got '" + value + "'");
      have_start = true;
    } else if (arg == "--goal") {
      if (!parse_pose(value, request.goal))
        return usage("--goal wants x,y,yaw, got '" + value + "'");
      have_goal = true;
    } else if (arg == "--planner") {
      if (!mavi::planner::is_known_planner(value)) return usage("unknown planner '" + value + "'");
      request.planner = value;
    } else if (arg == "--time") {
      if (!parse_number(value, request.time_budget_s) || !(request.time_budget_s > 0) ||
          !std::isfinite(request.time_budget_s))
        return usage("--time wants seconds > 0, got '" + value + "'");
    } else if (arg == "--seed") {
      std::size_t used = 0;
      try {
        if (value.empty() || value[0] == '-') throw std::invalid_argument("negative");
        request.seed = std::stoull(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != value.size())
        return usage("--seed wants a non-negative integer, got '" + value + "'");
    } else if (arg == "--png") {
      png = value;
    } else if (arg == "--footprint") {
      const std::size_t comma = value.find(',');
      double l = 0, w = 0;
      if (comma == std::string::npos || !parse_number(value.substr(0, comma), l) ||
          !parse_number(value.substr(comma + 1), w) || !(l > 0 && l < 10) || !(w > 0 && w < 10))
        return usage("--footprint wants length,width in m (each in (0, 10)), got '" + value + "'");
      map_params.footprint.length_m = l;
      map_params.footprint.width_m = w;
    } else if (arg == "--margin") {
      if (!parse_number(value, map_params.footprint.margin_m) ||
          !(map_params.footprint.margin_m >= 0 && map_params.footprint.margin_m < 5))
        return usage("--margin wants metres in [0, 5), got '" + value + "'");
    } else if (arg == "--turn-weight") {
      if (!parse_number(value, planner_params.turn_weight) ||
          !(planner_params.turn_weight > 0 && planner_params.turn_weight < 100))
        return usage("--turn-weight wants m/rad in (0, 100), got '" + value + "'");
    } else if (arg == "--path-csv") {
      path_csv = value;
    } else if (arg == "--clearance-weight") {
      if (!parse_number(value, planner_params.clearance_weight) ||
          !(planner_params.clearance_weight >= 0 && planner_params.clearance_weight < 1000))
        return usage("--clearance-weight wants a weight in [0, 1000), got '" + value + "'");
    } else if (arg == "--headings") {
      if (value != "plan" && value != "steady")
        return usage("--headings wants plan or steady, got '" + value + "'");
      steady = value == "steady";
    } else {
      return usage("unknown option " + arg);
    }
  }
  if (map_file.empty() || !have_start || !have_goal)
    return usage("--map, --start and --goal are required");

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
