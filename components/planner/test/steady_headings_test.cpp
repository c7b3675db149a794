#include "mavi/planner/steady_headings.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mavi/planner/path_check.hpp"

using namespace mavi;
using namespace mavi::planner;

namespace {

// An empty 8 m × 6 m room with walls one cell thick, at 0.05 m.
mavi::mapping::OccupancyGrid room() {
  mavi::mapping::OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 160;
  g.height = 120;
  g.data.assign(160 * 120, 0);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x)
      if (x == 0 || y == 0 || x == 159 || y == 119)
        g.data[static_cast<std::size_t>(y) * 160 + x] = 100;
  return g;
}

double total_turn(const std::vector<Pose2D>& path) {
  double turn = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    turn += std::abs(std::remainder(path[i].yaw - path[i - 1].yaw, 2 * M_PI));
  return turn;
}

}  // namespace

TEST(SteadyHeadings, AWanderingHeadingInOpenSpaceIsHeldAndTurnedOnceAtTheGoal) {
  PlanningMapParams params;
  params.footprint = {0.66, 0.60, 0.10};
  const PlanningMap map(room(), params);
  // Straight across the room, the heading swinging round the long way as a sampling planner
  // may leave it: 0, −2, 2.5 (through ±π), then the goal's π/2.
  const std::vector<Pose2D> path{{1.5, 3, 0}, {3, 3, -2.0}, {5, 3, 2.5}, {6.5, 3, M_PI / 2}};
  const std::vector<Pose2D> steady = steady_headings(map, path);
  std::vector<Pose2D> in_grid;
  for (const Pose2D& p : steady) in_grid.push_back(map.to_grid(p));
  EXPECT_TRUE(path_valid(map, in_grid));
  EXPECT_NEAR(total_turn(steady), M_PI / 2, 1e-6) << "one quarter turn, at the goal";
  EXPECT_GT(total_turn(path), 4.0);
  EXPECT_DOUBLE_EQ(steady.front().yaw, 0.0);
  EXPECT_NEAR(steady.back().x, 6.5, 1e-9);
  EXPECT_DOUBLE_EQ(steady.back().yaw, M_PI / 2);
}

TEST(SteadyHeadings, NearAWallTheHeadingTurnsWhereTheHeldOneWouldHitIt) {
  // A 0.85 m wide slot (x 3.55 … 4.40) in a wall across the room at y = 3: the 0.66 m × 0.60 m
  // base with 0.10 m margins fits through only with its 0.60 m side across (0.80 m), that is at a
  // heading of ±π/2, and the plan says so there; held at 0 it would not fit (0.86 m).
  auto grid = room();
  for (int x = 1; x < 159; ++x)
    if (x < 71 || x > 87) grid.data[static_cast<std::size_t>(60) * 160 + x] = 100;
  PlanningMapParams params;
  params.footprint = {0.66, 0.60, 0.10};
  const PlanningMap map(grid, params);
  const std::vector<Pose2D> path{
      {3.975, 1.0, 0}, {3.975, 2.2, M_PI / 2}, {3.975, 3.8, M_PI / 2}, {3.975, 5.0, 0}};
  std::vector<Pose2D> in_grid;
  for (const Pose2D& p : path) in_grid.push_back(map.to_grid(p));
  ASSERT_TRUE(path_valid(map, in_grid)) << "the test's own plan must be valid";
  const std::vector<Pose2D> steady = steady_headings(map, path);
  in_grid.clear();
  for (const Pose2D& p : steady) in_grid.push_back(map.to_grid(p));
  EXPECT_TRUE(path_valid(map, in_grid));
  int in_slot = 0;
  for (const Pose2D& p : steady) {
    if (std::abs(p.y - 3.0) >= 0.05) continue;
    ++in_slot;
    EXPECT_NEAR(std::abs(std::remainder(p.yaw, 2 * M_PI)), M_PI / 2, 0.05)
        << "in the slot at y " << p.y;
  }
  EXPECT_GT(in_slot, 0);
  EXPECT_LT(total_turn(steady), total_turn(path) + 1e-9);
}

TEST(SteadyHeadings, TheTurnToTheGoalIsMadeBeforeADoorWhereItGivesRoom) {
  // A 0.95 m door (x 3.50 … 4.45) in a wall across the room at y = 3. Held at 0 the 0.66 m side is
  // across: it fits with 0.07 m margins, but leaves 0.14 m on each side; turned a quarter, the
  // 0.60 m side leaves 0.17 m. The goal's heading is π/2: the quarter turn is made anyway, and
  // before the door rather than at the goal.
  auto grid = room();
  for (int x = 1; x < 159; ++x)
    if (x < 70 || x > 88) grid.data[static_cast<std::size_t>(60) * 160 + x] = 100;
  PlanningMapParams params;
  params.footprint = {0.66, 0.60, 0.07};
  const PlanningMap map(grid, params);
  const std::vector<Pose2D> path{{3.975, 1.0, 0}, {3.975, 5.0, 0}, {3.975, 5.0, M_PI / 2}};
  std::vector<Pose2D> in_grid;
  for (const Pose2D& p : path) in_grid.push_back(map.to_grid(p));
  ASSERT_TRUE(path_valid(map, in_grid)) << "held at 0 it fits";
  const std::vector<Pose2D> steady = steady_headings(map, path);
  in_grid.clear();
  double least = 1e9;
  for (const Pose2D& p : steady) {
    in_grid.push_back(map.to_grid(p));
    least = std::min(least, footprint_clearance(map, in_grid.back()));
    if (std::abs(p.y - 3.0) < 0.05) {
      EXPECT_NEAR(std::abs(std::remainder(p.yaw, 2 * M_PI)), M_PI / 2, 0.09)
          << "in the door at y " << p.y;
    }
  }
  EXPECT_TRUE(path_valid(map, in_grid));
  EXPECT_GT(least, 0.15) << "square-on: about 0.17 m (less the cells' discs)";
  EXPECT_NEAR(total_turn(steady), M_PI / 2, 1e-6) << "one quarter turn";
  EXPECT_DOUBLE_EQ(steady.back().yaw, M_PI / 2);
}
