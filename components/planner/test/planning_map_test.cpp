#include "mavi/planner/planning_map.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "floor_plan.hpp"
#include "mavi/planner/path_check.hpp"

namespace mavi::planner {
namespace {

// 4 m × 4 m at 0.05 m with a one-cell wall x ∈ [2.00, 2.05).
PlanningMap wall_map() {
  mapping::OccupancyGrid g = floor_plan::empty_grid(4, 4, 0.05);
  floor_plan::fill(g, 2.0, 0, 2.05, 4);
  return PlanningMap(g);
}

TEST(PlanningMap, FootprintAgainstAWallSquareOnAndTurned) {
  const PlanningMap map = wall_map();
  // The wall's cells count as discs of radius 0.05/√2 around x = 2.025: their edge is at
  // 1.98964. Square-on, the footprint's side (x + 0.21) must stay 0.05 short of it.
  const double edge = 2.025 - 0.05 / std::sqrt(2.0);
  const double square_on = edge - 0.05 - 0.21, turned = edge - 0.05 - 0.21 * std::sqrt(2.0);
  EXPECT_TRUE(map.valid(square_on - 0.002, 2.0, 0));
  EXPECT_FALSE(map.valid(square_on + 0.002, 2.0, 0));
  EXPECT_TRUE(map.valid(square_on - 0.002, 2.0, M_PI / 2));  // the square looks the same
  // At 45° the corner leads: where square-on fits, turned does not. (At y = 2.025, a cell
  // centre's height, the nearest disc is straight ahead of the corner.)
  EXPECT_FALSE(map.valid(square_on - 0.002, 2.025, M_PI / 4));
  EXPECT_TRUE(map.valid(turned - 0.002, 2.025, M_PI / 4));
  EXPECT_FALSE(map.valid(turned + 0.002, 2.025, M_PI / 4));
  // The model's conservatism against the wall's true face (x = 2.0) stays under 0.21 cells.
  EXPECT_LT((2.0 - 0.26) - square_on, 0.21 * 0.05 + 1e-9);
}

TEST(PlanningMap, RectangularFootprintTurnsItsLongSide) {
  mapping::OccupancyGrid g = floor_plan::empty_grid(4, 4, 0.05);
  floor_plan::fill(g, 2.0, 0, 2.05, 4);
  PlanningMapParams params;
  params.footprint = {0.66, 0.30, 0.05};
  const PlanningMap map(g, params);
  EXPECT_TRUE(map.valid(1.7, 2.0, M_PI / 2));  // long side along the wall: 0.15 + 0.05 + ρ fits
  EXPECT_FALSE(map.valid(1.7, 2.0, 0));        // long side towards it: 0.33 does not
}

TEST(PlanningMap, UnknownCellsAndTheOutside) {
  mapping::OccupancyGrid g = floor_plan::empty_grid(4, 4, 0.05);
  floor_plan::fill(g, 0, 0, 1, 4, -1);
  const PlanningMap blocked(g);
  PlanningMapParams open;
  open.unknown_is_obstacle = false;
  const PlanningMap free(g, open);
  EXPECT_TRUE(blocked.obstacle(5, 5));
  EXPECT_FALSE(free.obstacle(5, 5));
  EXPECT_TRUE(free.unknown(5, 5));
  EXPECT_FALSE(blocked.valid(1.1, 2.0, 0));
  EXPECT_TRUE(free.valid(1.1, 2.0, 0));
  // Beyond the map is an obstacle, and no state is valid there.
  EXPECT_TRUE(blocked.obstacle(-1, 3));
  EXPECT_FALSE(blocked.valid(-0.1, 2.0, 0));
  EXPECT_FALSE(free.valid(0.2, 2.0, 0));  // the footprint would stick out of the map
  EXPECT_FALSE(free.valid(2.0, NAN, 0));
}

TEST(PlanningMap, CostGrowsTowardsObstacles) {
  const PlanningMap map = wall_map();
  EXPECT_EQ(map.cost(0.9, 2.0), 0.0);  // 1 m of clearance: more than 0.21 + 0.3
  double last = 0;
  for (double x = 1.45; x <= 1.74; x += 0.04) {
    const double c = map.cost(x, 2.0);
    EXPECT_GE(c, last);
    EXPECT_LE(c, 1.0);
    last = c;
  }
  EXPECT_GT(last, 0.5);
  EXPECT_NEAR(map.clearance(1.5, 2.0), 2.025 - 1.5 - 0.05 / std::sqrt(2.0), 1e-6);
}

TEST(PlanningMap, MayConnectOnlyThroughAGapTheFootprintCanUse) {
  mapping::OccupancyGrid g = floor_plan::empty_grid(4, 4, 0.05);
  floor_plan::fill(g, 2.0, 0, 2.1, 4);
  const PlanningMap closed(g);
  EXPECT_FALSE(closed.may_connect(1, 2, 3, 2));
  EXPECT_TRUE(closed.may_connect(1, 1, 1, 3));
  floor_plan::fill(g, 2.0, 1.5, 2.1, 2.5, 0);  // a 1 m doorway
  EXPECT_TRUE(PlanningMap(g).may_connect(1, 2, 3, 2));
}

TEST(PlanningMap, FramesRoundTrip) {
  mapping::OccupancyGrid g = floor_plan::empty_grid(4, 4, 0.05);
  g.origin_x = -3, g.origin_y = 1.5, g.origin_yaw = 0.7;
  const PlanningMap map(g);
  const Pose2D p{1.0, 2.0, 3.0};
  const Pose2D q = map.to_map(map.to_grid(p));
  EXPECT_NEAR(q.x, p.x, 1e-12);
  EXPECT_NEAR(q.y, p.y, 1e-12);
  EXPECT_NEAR(q.yaw, p.yaw, 1e-12);
  const Pose2D corner = map.to_grid({-3, 1.5, 0.7});
  EXPECT_NEAR(corner.x, 0, 1e-12);
  EXPECT_NEAR(corner.y, 0, 1e-12);
  EXPECT_NEAR(corner.yaw, 0, 1e-12);
}

TEST(PlanningMap, RejectsMalformedInput) {
  mapping::OccupancyGrid g = floor_plan::empty_grid(4, 4, 0.05);
  g.data.pop_back();
  EXPECT_THROW(PlanningMap{g}, std::invalid_argument);
  g = floor_plan::empty_grid(4, 4, 0.05);
  PlanningMapParams bad;
  bad.footprint.margin_m = -0.1;
  EXPECT_THROW(PlanningMap(g, bad), std::invalid_argument);
}

TEST(PathCheck, MotionsAreCheckedAtTheResolution) {
  const PlanningMap map = wall_map();
  EXPECT_EQ(motion_steps(map, {0, 0, 0}, {1, 0, 0}), 20);
  EXPECT_EQ(motion_steps(map, {0, 0, 0}, {0, 0, M_PI}),
            int(std::ceil(M_PI * 0.21 * std::sqrt(2.0) / 0.05)));
  EXPECT_EQ(motion_steps(map, {0, 0, 0}, {1, 0, 0.5}),
            int(std::ceil((1 + 0.5 * 0.21 * std::sqrt(2.0)) / 0.05)));
  EXPECT_TRUE(motion_valid(map, {1.0, 1.0, 0}, {1.0, 3.0, 0}));
  EXPECT_FALSE(motion_valid(map, {1.0, 2.0, 0}, {3.0, 2.0, 0}));  // through the wall
  double t = -1;
  EXPECT_FALSE(motion_valid(map, {1.0, 2.0, 0}, {3.0, 2.0, 0}, &t));
  EXPECT_NEAR(t, 0.35, 0.03);  // valid up to x ≈ 1.73 of 1 → 3
  // Turning in place beside the wall: square-on fits, the corners sweep into it.
  EXPECT_FALSE(motion_valid(map, {1.72, 2.0, 0}, {1.72, 2.0, M_PI / 2}));
  EXPECT_TRUE(path_valid(map, {{1.0, 1.0, 0}, {1.0, 3.0, 0}, {0.6, 3.0, 1.0}}));
  EXPECT_FALSE(path_valid(map, {}));
  EXPECT_DOUBLE_EQ(path_length({{0, 0, 0}, {3, 4, 1}, {3, 5, 2}}), 6.0);
}

}  // namespace
}  // namespace mavi::planner
