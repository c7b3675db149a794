#include "mavi/station/proximity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mavi/collision_monitor/obstacle_sensors.hpp"

namespace mavi::station {
namespace {

using collision_monitor::CollisionMonitorParams;
using collision_monitor::ObstaclePoint;

CollisionMonitorParams footprint() {
  CollisionMonitorParams f;
  f.half_length = 0.33;
  f.half_width = 0.30;
  return f;
}

double deg(double d) { return d * M_PI / 180; }

TEST(Proximity, SectorZeroIsCentredOnXAndTheyCountCounterClockwise) {
  EXPECT_EQ(proximity_sector(0), 0);
  EXPECT_EQ(proximity_sector(deg(14.9)), 0);
  EXPECT_EQ(proximity_sector(deg(-15)), 0);
  EXPECT_EQ(proximity_sector(deg(-15.1)), 11);
  EXPECT_EQ(proximity_sector(deg(15)), 1);
  EXPECT_EQ(proximity_sector(deg(90)), 3);   // left
  EXPECT_EQ(proximity_sector(deg(180)), 6);  // behind
  EXPECT_EQ(proximity_sector(deg(-180)), 6);
  EXPECT_EQ(proximity_sector(deg(-90)), 9);  // right
  EXPECT_EQ(proximity_sector(deg(345)), 0);
  EXPECT_EQ(proximity_sector(deg(705)), 0);
}

TEST(Proximity, TheNearestPerSectorFromTheFootprint) {
  const std::vector<ObstaclePoint> points = {
      {1.33, 0.0, "lidar"},   // 1 m ahead of the front
      {0.83, 0.05, "lidar"},  // 0.5 m ahead: nearer, same sector
      {0.0, 0.70, "lidar"},   // 0.4 m left of the side
      {-0.43, 0.0, "lidar"},  // 0.1 m behind
      {0.1, 0.1, "lidar"},    // inside the footprint: touching, 0
  };
  const ProximitySectors s = proximity_sectors(points, footprint());
  ASSERT_TRUE(s[0]);
  EXPECT_NEAR(*s[0], 0.5, 1e-9);
  ASSERT_TRUE(s[3]);
  EXPECT_NEAR(*s[3], 0.4, 1e-9);
  ASSERT_TRUE(s[6]);
  EXPECT_NEAR(*s[6], 0.1, 1e-9);
  ASSERT_TRUE(s[2]);  // (0.1, 0.1), at 45°: sector 2 begins there
  EXPECT_EQ(*s[2], 0.0);
  for (int i : {1, 4, 5, 7, 8, 9, 10, 11}) EXPECT_FALSE(s[static_cast<std::size_t>(i)]) << i;
}

TEST(Proximity, UltrasonicRangesThroughTheCollisionMonitorsSensors) {
  // One sensor at the front-left corner looking 45° left; one at the back looking back.
  std::vector<robot::PlanarMount> mounts(2);
  mounts[0] = {"ultrasonic_0", 0.33, 0.30, 0.2, deg(45)};
  mounts[1] = {"ultrasonic_1", -0.33, 0.0, 0.2, deg(180)};
  collision_monitor::ObstacleSensors sensors({}, footprint(), mounts);
  sensors.add_range(1.0, 0, 0.5, 0.0, 0.02);  // a narrow cone: three points at one place
  sensors.add_range(1.0, 1, std::numeric_limits<double>::infinity(), 0.5, 0.02);  // nothing
  const ProximitySectors s = proximity_sectors(sensors.points(1.1), footprint());
  // The echo at (0.33 + 0.5 cos 45°, 0.30 + 0.5 sin 45°) = (0.684, 0.654): at 43.7°, sector 1,
  // 0.5 m from the corner.
  ASSERT_TRUE(s[1]);
  EXPECT_NEAR(*s[1], 0.5, 1e-6);
  EXPECT_FALSE(s[6]);
  EXPECT_FALSE(proximity_sectors(sensors.points(2.0), footprint())[1]) << "timed out";
}

TEST(Proximity, NonFinitePointsAreLeftOut) {
  const std::vector<ObstaclePoint> points = {{NAN, 0, "x"}, {0, INFINITY, "x"}};
  for (const auto& s : proximity_sectors(points, footprint())) EXPECT_FALSE(s);
}

}  // namespace
}  // namespace mavi::station
