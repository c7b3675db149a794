#include "mavi/planner/path_blocking.hpp"

#include <gtest/gtest.h>

namespace mavi::planner {
namespace {

// A free 10 m x 4 m map at 5 cm, with one known wall cell at (6.0, 2.5).
mapping::OccupancyGrid free_map() {
  mapping::OccupancyGrid m;
  m.resolution = 0.05;
  m.width = 200;
  m.height = 80;
  m.data.assign(static_cast<std::size_t>(m.width) * m.height, 0);
  m.data[static_cast<std::size_t>(50) * m.width + 120] = 100;
  return m;
}

// Along y = 2 from x = 1 to x = 9, facing +x.
std::vector<Pose2D> straight_path() {
  std::vector<Pose2D> path;
  for (double x = 1; x <= 9.01; x += 0.5) path.push_back({x, 2.0, 0.0});
  return path;
}

PathBlockingParams params() {
  PathBlockingParams p;
  p.lookahead_m = 3.0;
  p.half_length = 0.38;
  p.half_width = 0.35;
  return p;
}

TEST(PathBlocking, AReturnOnThePathAheadBlocksItAndOneBesideItDoesNot) {
  const Pose2D robot{2.0, 2.0, 0.0};
  // base_link: 1.5 m ahead on the path; 1.5 m ahead but 0.6 m to the left (outside the 0.35 m).
  const auto hits =
      returns_blocking_path(params(), straight_path(), robot, {{1.5, 0.0}, {1.5, 0.6}}, free_map());
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].first, 3.5, 1e-9);
  EXPECT_NEAR(hits[0].second, 2.0, 1e-9);
}

TEST(PathBlocking, OnlyTheLookaheadCountsAndTheRobotsHeadingPlacesTheReturns) {
  // 4 m ahead: beyond the 3 m of path looked at.
  EXPECT_TRUE(
      returns_blocking_path(params(), straight_path(), {2.0, 2.0, 0.0}, {{4.0, 0.0}}, free_map())
          .empty());
  // The robot at (2, 2.2) facing +y: a return 0.5 m ahead of it is at (2, 2.7), 0.7 m from the
  // path's line: not on it; one 1.5 m to its right is at (3.5, 2.2), within the footprint's 0.35 m
  // half width of the path: blocking.
  const auto hits = returns_blocking_path(params(), straight_path(), {2.0, 2.2, M_PI / 2},
                                          {{0.5, 0.0}, {0.0, -1.5}}, free_map());
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].first, 3.5, 1e-9);
  EXPECT_NEAR(hits[0].second, 2.2, 1e-9);
}

TEST(PathBlocking, AReturnNextToAnObstacleTheMapHasIsThatObstacle) {
  // The path past the known wall cell at (6.0, 2.5), a return on it and one 0.3 m from it.
  std::vector<Pose2D> path;
  for (double x = 5; x <= 9.01; x += 0.5) path.push_back({x, 2.5, 0.0});
  const Pose2D robot{5.0, 2.5, 0.0};
  const auto hits =
      returns_blocking_path(params(), path, robot, {{1.0 + 0.025, 0.025}, {1.3, 0.0}}, free_map());
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].first, 6.3, 1e-9);
}

}  // namespace
}  // namespace mavi::planner
