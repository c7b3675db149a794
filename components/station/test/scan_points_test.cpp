#include "mavi/station/scan_points.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mavi::station {
namespace {

TEST(ScanPoints, BeamsGoThroughTheMountAndThePoseIntoMap) {
  // Four beams at 0, 90, 180, 270° of 1 m; the laser 0.2 m ahead of base_link, turned by 90°;
  // the robot at (2, 3) facing +y (yaw 90°).
  const std::vector<float> r = {1, 1, 1, 1};
  const auto p = scan_points_in_map(r, 0, M_PI / 2, 0.1, 12, {0.2, 0, M_PI / 2}, {2, 3, M_PI / 2});
  ASSERT_EQ(p.size(), 8u);
  // The laser in map: (2, 3.2), facing −x (yaw 180°). Beam 0 goes −x: (1, 3.2).
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  EXPECT_DOUBLE_EQ(p[1], 3.2);
  EXPECT_DOUBLE_EQ(p[2], 2.0);  // beam 1 at 270° in map: −y
  EXPECT_DOUBLE_EQ(p[3], 2.2);
  EXPECT_DOUBLE_EQ(p[4], 3.0);
  EXPECT_DOUBLE_EQ(p[5], 3.2);
}

TEST(ScanPoints, InvalidBeamsAreLeftOutAndValuesRoundedToCentimetres) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> r = {0.05f, inf, NAN, 13.0f, 1.23456f};
  const auto p = scan_points_in_map(r, 0, 0, 0.15, 12, {}, {});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0], 1.23);
  EXPECT_DOUBLE_EQ(p[1], 0.0);
}

TEST(ScanPoints, ManyBeamsAreThinnedEvenly) {
  const std::vector<float> r(2000, 2.0f);
  const auto p = scan_points_in_map(r, -M_PI, 2 * M_PI / 2000, 0.15, 12, {}, {}, 720);
  EXPECT_EQ(p.size(), 2u * 667);  // every 3rd of 2000
}

}  // namespace
}  // namespace mavi::station
