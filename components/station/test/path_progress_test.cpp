#include "mavi/station/path_progress.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mavi::station {
namespace {

TEST(PathProgress, TheRestOfThePathFromTheNearestPoint) {
  // An L: 4 m along x, then 3 m along y.
  const std::vector<PathPoint> path = {{0, 0}, {2, 0}, {4, 0}, {4, 3}};
  EXPECT_NEAR(*distance_left(path, 0, 0), 7, 1e-9);
  EXPECT_NEAR(*distance_left(path, 1, 0.2), 6, 1e-9) << "off the path: from the projection";
  EXPECT_NEAR(*distance_left(path, 4, 1), 2, 1e-9);
  EXPECT_NEAR(*distance_left(path, 4, 3), 0, 1e-9);
  EXPECT_NEAR(*distance_left(path, 5, 4), 0, 1e-9) << "past the end";
  EXPECT_NEAR(*distance_left(path, -1, 0), 7, 1e-9) << "before the start";
}

TEST(PathProgress, EmptyAndOnePointPaths) {
  EXPECT_FALSE(distance_left({}, 0, 0));
  EXPECT_NEAR(*distance_left({{3, 4}}, 0, 0), 5, 1e-9);
  EXPECT_NEAR(*distance_left({{1, 1}, {1, 1}}, 0, 1), 0, 1e-9) << "a zero-length segment";
}

TEST(PathProgress, OfTwoEquallyNearSegmentsTheLaterCounts) {
  // Out 2 m and back: at the start both legs are equally near; the robot is taken as on its way
  // back (the later), so the distance is what remains of the return.
  const std::vector<PathPoint> path = {{0, 0}, {2, 0}, {0, 0.0}};
  EXPECT_NEAR(*distance_left(path, 1, 0), 1, 1e-9);
}

}  // namespace
}  // namespace mavi::station
