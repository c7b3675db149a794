#include "mavi/mapping/scan_matcher.hpp"

#include <gtest/gtest.h>

#include "synthetic_world.hpp"

using namespace mavi;
using namespace mavi::mapping;
using namespace mavi::mapping::testing;

namespace {

// A map of the loop world seen from a few poses, and a scan from `pose` as matcher points.
TiledMap world_map(const std::vector<Segment>& world, double resolution) {
  TiledMap map(resolution);
  for (const Pose2D& p : {Pose2D{1.5, 1.5, 0}, Pose2D{4, 1.5, 0}, Pose2D{1.5, 4, 1.57}}) {
    for (int b = 0; b < 720; ++b) {
      const double a = b * M_PI / 360;
      const double r = cast(world, p.x, p.y, a, 12);
      if (r < 12) map.add_beam(p.x, p.y, p.x + r * std::cos(a), p.y + r * std::sin(a), true);
    }
  }
  map.finish_update();
  return map;
}

std::vector<ScanPoint> scan_from(const std::vector<Segment>& world, const Pose2D& pose) {
  std::vector<ScanPoint> points;
  for (int b = 0; b < 360; ++b) {
    const double a = -M_PI + b * M_PI / 180;
    const double r = cast(world, pose.x, pose.y, pose.yaw + a, 12);
    if (r < 12) points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return points;
}

}  // namespace

// The walls of loop_world() lie on cell boundaries, where a wall's hits fall in the cells on
// one side and the matcher sees it half a cell off; shifted by a fraction of a cell they are
// where walls in a real map are, anywhere in their cells, and the error is the quantization's.
std::vector<Segment> shifted_world() {
  std::vector<Segment> w = loop_world();
  for (Segment& s : w) s.x0 += 0.013, s.x1 += 0.013, s.y0 += 0.037, s.y1 += 0.037;
  return w;
}

TEST(ScanMatcher, FindsThePoseFromTenCentimetresAndFiveDegreesOff) {
  const auto world = shifted_world();
  const TiledMap map = world_map(world, 0.05);
  const Pose2D truth{2.3, 1.9, 0.2};
  const auto points = scan_from(world, truth);
  for (const Pose2D& off : {Pose2D{0.1, 0, 0}, Pose2D{0, -0.1, 0}, Pose2D{0.07, 0.07, 0.087},
                            Pose2D{-0.05, 0.08, -0.087}}) {
    const Pose2D guess{truth.x + off.x, truth.y + off.y, truth.yaw + off.yaw};
    const MatchResult m = match_scan(map, points, guess);
    EXPECT_NEAR(m.pose.x, truth.x, 0.015) << off.x << " " << off.y << " " << off.yaw;
    EXPECT_NEAR(m.pose.y, truth.y, 0.015) << off.x << " " << off.y << " " << off.yaw;
    EXPECT_NEAR(m.pose.yaw, truth.yaw, 0.005) << off.x << " " << off.y << " " << off.yaw;
    EXPECT_LT(m.cost, scan_cost(map, points, guess));
  }
}

TEST(ScanMatcher, APriorHoldsTheUnconstrainedDirection) {
  // Only one wall, along x: x is unconstrained by the scan, and the prior must keep it.
  const std::vector<Segment> wall = {{-10, 2.013, 10, 2.013}};
  TiledMap map(0.05);
  for (int b = 0; b < 180; ++b) {
    const double a = b * M_PI / 180;
    const double r = cast(wall, 0, 0, a, 12);
    if (r < 12) map.add_beam(0, 0, r * std::cos(a), r * std::sin(a), true);
  }
  map.finish_update();
  const auto points = scan_from(wall, Pose2D{0, 0, 0});
  MatchPrior prior{Pose2D{0.3, 0, 0}, Eigen::Vector3d(1e4, 1e4, 1e4).asDiagonal(), 0.01};
  const MatchResult m = match_scan(map, points, Pose2D{0.3, 0.05, 0}, {}, &prior);
  EXPECT_NEAR(m.pose.x, 0.3, 0.02);  // held by the prior
  EXPECT_NEAR(m.pose.y, 0.0,
              0.02);  // found by the scan from 5 cm off, to within the wall's quantization
}
