#include "mavi/planner/planner.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "floor_plan.hpp"
#include "mavi/planner/path_check.hpp"
#include "test_maps.hpp"

namespace mavi::planner {
namespace {

const char* const kPlanners[] = {"rrtstar", "informed_rrtstar", "bitstar", "prmstar"};

PlanRequest request(Pose2D start, Pose2D goal, const char* planner = "rrtstar", double budget = 2.0,
                    std::uint64_t seed = 1) {
  PlanRequest r;
  r.start = start;
  r.goal = goal;
  r.planner = planner;
  r.time_budget_s = budget;
  r.seed = seed;
  return r;
}

// Valid at resolution: path_valid (every motion checked at the map's resolution, as the planner
// does), and — the guarantee path_check.hpp states for the instants in between — every pose
// 0.01 m of footprint sweep apart valid with the margin less half a cell.
void expect_valid(const mapping::OccupancyGrid& grid, const PlanningMap& map,
                  const std::vector<Pose2D>& path) {
  ASSERT_FALSE(path.empty());
  std::vector<Pose2D> in_grid;
  for (const Pose2D& p : path) in_grid.push_back(map.to_grid(p));
  EXPECT_TRUE(path_valid(map, in_grid));
  PlanningMapParams within = map.params();
  within.footprint.margin_m -= map.resolution() / 2;
  const PlanningMap lenient(grid, within);
  const double r_c = map.params().footprint.circumscribed_radius();
  for (std::size_t i = 1; i < in_grid.size(); ++i) {
    const Pose2D a = in_grid[i - 1], b = in_grid[i];
    const double sweep =
        std::hypot(b.x - a.x, b.y - a.y) + r_c * std::abs(std::remainder(b.yaw - a.yaw, 2 * M_PI));
    const int fine = std::max(1, int(std::ceil(sweep / 0.01)));
    for (int k = 0; k <= fine; ++k) {
      const Pose2D p = interpolate(a, b, double(k) / fine);
      ASSERT_TRUE(lenient.valid(p.x, p.y, p.yaw))
          << "segment " << i << " at t = " << double(k) / fine;
    }
  }
}

void expect_ok(const PlanResult& r, const PlanRequest& q, const mapping::OccupancyGrid& grid,
               const PlanningMap& map) {
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_NEAR(r.path.front().x, q.start.x, 1e-9);
  EXPECT_NEAR(r.path.front().y, q.start.y, 1e-9);
  EXPECT_NEAR(r.path.back().x, q.goal.x, 1e-9);
  EXPECT_NEAR(r.path.back().y, q.goal.y, 1e-9);
  EXPECT_NEAR(std::remainder(r.path.back().yaw - q.goal.yaw, 2 * M_PI), 0, 1e-9);
  EXPECT_NEAR(r.length_m, path_length(r.path), 1e-9);
  expect_valid(grid, map, r.path);
}

// ── Typed failures, each with a case that causes it ─────────────────────────────────────────

TEST(PlannerFailures, InvalidInput) {
  const PlanningMap map(test::corridor_map());
  const Pose2D a{1, 2, 0}, b{12, 2, 0};
  for (const PlanRequest& q :
       {request({NAN, 2, 0}, b), request(a, {12, 2, INFINITY}), request(a, b, "rrt"),
        request(a, b, "rrtstar", 0), request(a, b, "rrtstar", NAN), request({-1, 2, 0}, b),
        request(a, {12, 7, 0})}) {
    const PlanResult r = plan(map, q);
    EXPECT_EQ(r.status, PlanStatus::kInvalidInput) << r.message;
    EXPECT_TRUE(r.path.empty());
    EXPECT_FALSE(r.message.empty());
  }
  PlannerParams bad;
  bad.guide_probability = 1.5;
  EXPECT_EQ(plan(map, request(a, b), bad).status, PlanStatus::kInvalidInput);
}

TEST(PlannerFailures, StartInCollision) {
  const PlanningMap map(test::corridor_map());
  // 0.25 m from the wall's face: the square's side would be 0.04 m from it, less than the margin.
  const PlanResult r = plan(map, request({1, 1.25, 0}, {12, 2, 0}));
  EXPECT_EQ(r.status, PlanStatus::kStartInCollision) << r.message;
  EXPECT_TRUE(r.path.empty());
}

TEST(PlannerFailures, GoalInCollisionOrUnknown) {
  mapping::OccupancyGrid grid = test::corridor_map();
  floor_plan::fill(grid, 10, 1.0, 14, 3.0, -1);  // the corridor's far end unexplored
  const PlanningMap map(grid);
  EXPECT_EQ(plan(map, request({1, 2, 0}, {6, 0.95, 0})).status,
            PlanStatus::kGoalInCollision);  // in the wall
  EXPECT_EQ(plan(map, request({1, 2, 0}, {12, 2, 0})).status,
            PlanStatus::kGoalInCollision);  // unknown
  // Also where unknown space is not an obstacle: a goal there is still refused.
  PlanningMapParams open;
  open.unknown_is_obstacle = false;
  const PlanResult r = plan(PlanningMap(grid, open), request({1, 2, 0}, {12, 2, 0}));
  EXPECT_EQ(r.status, PlanStatus::kGoalInCollision) << r.message;
  EXPECT_NE(r.message.find("unknown"), std::string::npos);
}

TEST(PlannerFailures, NoPathThroughAClosedWallAtOnce) {
  mapping::OccupancyGrid grid = test::corridor_map();
  floor_plan::fill(grid, 7, 1.0, 7.1, 3.0);
  const PlanResult r = plan(PlanningMap(grid), request({1, 2, 0}, {12, 2, 0}, "rrtstar", 5.0));
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << r.message;
  EXPECT_TRUE(r.path.empty());
  EXPECT_LT(r.planning_ms, 1000.0);  // decided by the components, not by running the budget out
}

TEST(PlannerFailures, NoPathWithinTheBudget) {
  // 0.50 m: the cells in the doorway may hold the base's centre (E >= 0.26 m), so the quick
  // test passes, but the footprint fits at no heading: the planner searches until the budget.
  const PlanningMap map(test::doorway_map(0.50));
  const PlanResult r = plan(map, request({1.0, 1.45, 0}, {3.0, 1.45, 0}, "rrtstar", 0.3));
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << r.message;
  EXPECT_TRUE(r.path.empty());
  EXPECT_GE(r.planning_ms, 300.0);
}

// ── The doorway ─────────────────────────────────────────────────────────────────────────────
// The inflated footprint's width is the narrowest gap the base can pass, square-on: the side,
// 0.42 m, plus the margin on both sides, 0.52 m. A doorway 0.1 m wider (0.62 m, 31 cells at
// 0.02 m) is passable, one 0.1 m narrower (0.42 m) is not.

TEST(PlannerDoorway, WiderByATenthIsPassable) {
  const mapping::OccupancyGrid grid = test::doorway_map(Footprint{}.inflated_width() + 0.1);
  const PlanningMap map(grid);
  for (const char* planner : kPlanners) {
    const PlanRequest q = request({1.0, 1.51, 0.3}, {3.0, 1.51, -0.2}, planner, 10.0);
    const PlanResult r = plan(map, q);
    expect_ok(r, q, grid, map);
    EXPECT_LT(r.length_m, 2.5) << planner;
  }
}

TEST(PlannerDoorway, NarrowerByATenthIsNot) {
  const PlanningMap map(test::doorway_map(Footprint{}.inflated_width() - 0.1));
  const PlanResult r = plan(map, request({1.0, 1.41, 0}, {3.0, 1.41, 0}, "rrtstar", 1.0));
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << r.message;
  EXPECT_TRUE(r.path.empty());
}

// ── Paths: valid, repeatable, clear of walls ────────────────────────────────────────────────

TEST(Planner, EveryPlannerOnAnOfficeFloorValidAndRepeatable) {
  const mapping::OccupancyGrid grid = floor_plan::office_floor(3, 24.0);
  const PlanningMap map(grid);
  const PlanRequest base = request({2.0, 2.0, 0.5}, {21.5, 21.0, -2.0});
  for (const char* planner : kPlanners) {
    PlanRequest q = base;
    q.planner = planner;
    const PlanResult first = plan(map, q), second = plan(map, q);
    expect_ok(first, q, grid, map);
    ASSERT_EQ(second.status, PlanStatus::kOk);
    EXPECT_FALSE(first.budget_cut) << planner;  // stopped by the count, so repeatable
    ASSERT_EQ(first.path.size(), second.path.size()) << planner;
    for (std::size_t i = 0; i < first.path.size(); ++i) {
      EXPECT_EQ(first.path[i].x, second.path[i].x) << planner << " pose " << i;
      EXPECT_EQ(first.path[i].y, second.path[i].y) << planner << " pose " << i;
      EXPECT_EQ(first.path[i].yaw, second.path[i].yaw) << planner << " pose " << i;
    }
    q.seed = 2;
    const PlanResult other = plan(map, q);
    expect_ok(other, q, grid, map);
    EXPECT_NE(other.path.size() == first.path.size() && other.length_m == first.length_m, true)
        << planner << ": another seed, another path";
    q.seed = 1;  // and the first seed again, after other runs: the same path as the first time
    const PlanResult again = plan(map, q);
    ASSERT_EQ(again.path.size(), first.path.size()) << planner;
    EXPECT_EQ(again.length_m, first.length_m) << planner;
  }
}

TEST(Planner, MapFrameWithAnOffsetAndATurn) {
  mapping::OccupancyGrid grid = test::corridor_map();
  grid.origin_x = 10, grid.origin_y = -5, grid.origin_yaw = M_PI / 2;  // the corridor runs along y
  const PlanningMap map(grid);
  const PlanRequest q = request(map.to_map({1, 2, 0}), map.to_map({13, 2.5, 1}));
  expect_ok(plan(map, q), q, grid, map);
}

// ±π: OMPL's SO(2) range is [−π, π), so a heading of exactly π given to it aborted the process
// (an assertion in OMPL's distance) — the navigator's whole process with it.
TEST(Planner, HeadingsOfExactlyPiPlanWithEveryPlanner) {
  const mapping::OccupancyGrid grid = test::corridor_map();
  const PlanningMap map(grid);
  for (const char* planner : {"rrtstar", "informed_rrtstar", "bitstar", "prmstar"})
    for (const double yaw : {M_PI, -M_PI}) {
      const PlanRequest q = request({1, 2, yaw}, {13, 2.5, yaw}, planner, 1.0);
      expect_ok(plan(map, q), q, grid, map);
    }
}

TEST(Planner, StartAtTheGoal) {
  const mapping::OccupancyGrid grid = test::corridor_map();
  const PlanningMap map(grid);
  const PlanRequest q = request({3, 2, 1}, {3, 2, 1});
  const PlanResult r = plan(map, q);
  expect_ok(r, q, grid, map);
  EXPECT_EQ(r.length_m, 0);
}

// Mean distance from the base's centre to the nearest obstacle, sampled every 0.05 m.
double mean_clearance(const PlanningMap& map, const std::vector<Pose2D>& path) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose2D a = map.to_grid(path[i - 1]), b = map.to_grid(path[i]);
    const int steps = std::max(1, int(std::hypot(b.x - a.x, b.y - a.y) / 0.05));
    for (int k = 0; k < steps; ++k, ++n) {
      const Pose2D p = interpolate(a, b, double(k) / steps);
      sum += map.clearance(p.x, p.y);
    }
  }
  return n ? sum / n : 0;
}

// Start and goal 0.35 m from the corridor's lower wall (its face at y = 1.0; the side of the base
// 0.14 m from it). The shortest path runs straight along the wall; with the cost the path moves
// out to where the base has its preferred gap, and back in at the ends.
TEST(Planner, TheCostKeepsThePathAwayFromTheWalls) {
  const mapping::OccupancyGrid grid = test::corridor_map();
  const PlanningMap map(grid);
  const PlanRequest q = request({1.0, 1.35, 0}, {13.0, 1.35, 0});
  PlannerParams shortest;
  shortest.clearance_weight = 0;
  const PlanResult with_cost = plan(map, q), without = plan(map, q, shortest);
  expect_ok(with_cost, q, grid, map);
  expect_ok(without, q, grid, map);
  const double c_with = mean_clearance(map, with_cost.path),
               c_without = mean_clearance(map, without.path);
  RecordProperty("mean_clearance_with_cost_m", std::to_string(c_with));
  RecordProperty("mean_clearance_without_m", std::to_string(c_without));
  std::printf(
      "corridor: mean clearance %.3f m with the cost, %.3f m without; length %.3f m vs %.3f m\n",
      c_with, c_without, with_cost.length_m, without.length_m);
  EXPECT_GT(c_with, 0.45);  // the preferred gap reached: 0.21 + 0.3 at the centre, less the ends
  EXPECT_GT(c_with, c_without + 0.08);
  EXPECT_LT(with_cost.length_m, without.length_m * 1.05);  // at little cost in length
}

}  // namespace
}  // namespace mavi::planner
