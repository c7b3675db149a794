// mavi_plan_offline --map <map.yaml> --start x,y,yaw --goal x,y,yaw
//                   [--planner rrtstar|informed_rrtstar|bitstar|prmstar] [--time S] [--seed N] [--png out.png]
//
// Plans once on a map_server map with the planning core's defaults (planner.hpp), computes the
// grid reference (grid_reference.hpp) and prints last
//   status=<ok|start_in_collision|goal_in_collision|no_path|invalid_input> length_m=<x> reference_length_m=<x> time_ms=<x>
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
#include "mavi/planner/planner.hpp"
#include "plan_png.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "mavi_plan_offline: " << why
            << "\nusage: mavi_plan_offline --map <map.yaml> --start x,y,yaw --goal x,y,yaw"
               " [--planner rrtstar|informed_rrtstar|bitstar|prmstar] [--time S] [--seed N] [--png out.png]\n";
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

bool parse_pose(const std::string& text, mavi::planner::Pose2D& pose) {
  const std::size_t a = text.find(','), b = a == std::string::npos ? a : text.find(',', a + 1);
  if (b == std::string::npos || text.find(',', b + 1) != std::string::npos) return false;
  return parse_number(text.substr(0, a), pose.x) && parse_number(text.substr(a + 1, b - a - 1), pose.y) &&
         parse_number(text.substr(b + 1), pose.yaw);
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_file, png;
  mavi::planner::PlanRequest request;
  bool have_start = false, have_goal = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage("option " + arg + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    if (arg == "--map") {
      map_file = value;
    } else if (arg == "--start") {
      if (!parse_pose(value, request.start)) return usage("--start wants x,y,yaw, got '" + value + "'");
      have_start = true;
    } else if (arg == "--goal") {
      if (!parse_pose(value, request.goal)) return usage("--goal wants x,y,yaw, got '" + value + "'");
      have_goal = true;
    } else if (arg == "--planner") {
      if (!mavi::planner::is_known_planner(value)) return usage("unknown planner '" + value + "'");
      request.planner = value;
    } else if (arg == "--time") {
      if (!parse_number(value, request.time_budget_s) || !(request.time_budget_s > 0) || !std::isfinite(request.time_budget_s))
        return usage("--time wants seconds > 0, got '" + value + "'");
    } else if (arg == "--seed") {
      std::size_t used = 0;
      try {
        if (value.empty() || value[0] == '-') throw std::invalid_argument("negative");
        request.seed = std::stoull(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != value.size()) return usage("--seed wants a non-negative integer, got '" + value + "'");
    } else if (arg == "--png") {
      png = value;
    } else {
      return usage("unknown option " + arg);
    }
  }
  if (map_file.empty() || !have_start || !have_goal) return usage("--map, --start and --goal are required");

  mavi::mapping::OccupancyGrid grid;
  try {
    grid = mavi::mapping::load_map(map_file);
  } catch (const std::exception& e) {
    std::cerr << "mavi_plan_offline: " << e.what() << "\n";
    return 1;
  }
  const mavi::planner::PlanningMap map(grid);
  const mavi::planner::PlanResult result = mavi::planner::plan(map, request);
  const mavi::planner::ReferenceResult reference = mavi::planner::grid_reference(map, request.start, request.goal);

  std::printf("map=%s cells=%dx%d resolution=%g planner=%s seed=%llu budget_s=%g\n", map_file.c_str(), grid.width,
              grid.height, grid.resolution, request.planner.c_str(), static_cast<unsigned long long>(request.seed),
              request.time_budget_s);
  std::printf("message=\"%s\" poses=%zu planner_ms=%.1f simplify_ms=%.1f reference_ms=%.1f reference_expanded=%zu\n",
              result.message.c_str(), result.path.size(), result.planner_ms, result.simplify_ms, reference.ms,
              reference.expanded);
  if (!png.empty() &&
      !mavi::planner::write_plan_png(png, grid, map, result.path, reference.path, request.start, request.goal))
    std::cerr << "mavi_plan_offline: could not write " << png << "\n";
  const bool ok = result.status == mavi::planner::PlanStatus::kOk;
  std::printf("status=%s length_m=%.3f reference_length_m=%.3f time_ms=%.1f\n", mavi::planner::to_string(result.status),
              ok ? result.length_m : NAN, reference.found ? reference.length_m : NAN, result.planning_ms);
  return ok ? 0 : 1;
}
