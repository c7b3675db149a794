#include "mavi/collision_monitor/obstacle_sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mavi::collision_monitor;

namespace {

CollisionMonitorParams square_footprint() {
  CollisionMonitorParams p;
  p.half_length = p.half_width = 0.21;
  p.horizon_s = 1.0;
  return p;
}

// Twelve sensors every 30°, 0.30 m out, each looking outwards: MAVI's ring.
std::vector<mavi::robot::PlanarMount> ring() {
  std::vector<mavi::robot::PlanarMount> m;
  for (int n = 0; n < 12; ++n) {
    const double a = n * M_PI / 6;
    m.push_back(
        {"ultrasonic_" + std::to_string(n), 0.30 * std::cos(a), 0.30 * std::sin(a), 0.2, a});
  }
  return m;
}

}  // namespace

TEST(ObstacleSensors, ScansAndRangesBecomePointsInBaseLinkAndExpire) {
  CollisionMonitorParams footprint = square_footprint();
  ObstacleSensors sensors({}, footprint, ring());
  // The laser 0.15 m ahead, turned to look left; a return at 1 m straight ahead of it.
  sensors.add_scan(10.0, {1.0f, std::numeric_limits<float>::infinity(), 0.05f}, 0.0, 0.1, 0.15,
                   12.0, 0.15, 0.0, M_PI / 2);
  auto points = sensors.points(10.1);
  ASSERT_EQ(points.size(), 1u);  // inf and below range_min dropped
  EXPECT_NEAR(points[0].x, 0.15, 1e-9);
  EXPECT_NEAR(points[0].y, 1.0, 1e-9);
  // Ultrasonic 3 looks left (90°), mounted 0.3 m out: an echo at 0.5 m is 0.8 m to the left.
  sensors.add_range(10.0, 3, 0.5, 0.52, 0.02);
  sensors.add_range(10.0, 6, std::numeric_limits<double>::infinity(), 0.52,
                    0.02);  // nothing in range
  points = sensors.points(10.1);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_NEAR(points[2].x, 0.0, 1e-9);
  EXPECT_NEAR(points[2].y, 0.8, 1e-9);
  EXPECT_STREQ(points[2].source, "ultrasonic_3");
  // Old data is not used, and a silent lidar is reported.
  EXPECT_EQ(sensors.points(10.4).size(), 1u);  // the ultrasonic expired after 0.3 s
  EXPECT_FALSE(sensors.lidar_lost(10.4));
  EXPECT_TRUE(sensors.lidar_lost(10.6));
  EXPECT_TRUE(sensors.points(10.6).empty());
  // A return from inside the base is the robot itself.
  sensors.add_scan(11.0, {0.3f}, 0.0, 0.1, 0.15, 12.0, -0.15, 0.0, 0.0);
  EXPECT_TRUE(sensors.points(11.0).empty());
}

// Where a sensor sits and looks is its mount's, whatever its number: a robot with two sensors,
// one looking back from the rear right corner.
TEST(ObstacleSensors, UltrasonicPointsFollowTheirMountsAndUnknownIndicesAreIgnored) {
  ObstacleSensors sensors(
      {}, square_footprint(),
      {{"ultrasonic_0", 0.2, 0.0, 0.2, 0.0}, {"corner", -0.2, -0.2, 0.2, M_PI}});
  sensors.add_range(1.0, 1, 0.4, 0.0, 0.02);  // a zero-width cone: three points on one spot
  sensors.add_range(1.0, 2, 0.4, 0.5, 0.02);  // no such sensor
  const auto points = sensors.points(1.0);
  ASSERT_EQ(points.size(), 3u);
  for (const auto& p : points) {
    EXPECT_NEAR(p.x, -0.6, 1e-9);
    EXPECT_NEAR(p.y, -0.2, 1e-9);
    EXPECT_STREQ(p.source, "corner");
  }
  // −inf: something closer than the sensor measures, taken at its minimum range.
  sensors.add_range(1.1, 0, -std::numeric_limits<double>::infinity(), 0.0, 0.05);
  EXPECT_NEAR(sensors.points(1.1).front().x, 0.25, 1e-9);
}

// The mounts of the robot description are the ring above: the description is what the monitor
// takes them from (mavi::CollisionMonitor), and it agrees with the sensors' layout.
TEST(ObstacleSensors, TheRobotDescriptionHasTwelveSensorsEveryThirtyDegrees) {
  const auto description = mavi::robot::RobotDescription::load(MAVI_ROBOT_URDF);
  const auto mounts = description.numbered_mounts("ultrasonic_");
  const auto expected = ring();
  ASSERT_EQ(mounts.size(), expected.size());
  for (std::size_t n = 0; n < mounts.size(); ++n) {
    EXPECT_EQ(mounts[n].frame, expected[n].frame);
    EXPECT_NEAR(mounts[n].x, expected[n].x, 1e-6) << n;
    EXPECT_NEAR(mounts[n].y, expected[n].y, 1e-6) << n;
    EXPECT_NEAR(std::remainder(mounts[n].yaw - expected[n].yaw, 2 * M_PI), 0.0, 1e-6) << n;
  }
}

TEST(ObstacleSensors, AMovingCommandStopsWhileTheLidarIsSilentAndStandingStillIsFree) {
  const CollisionMonitorParams p = square_footprint();
  ObstacleSensors sensors({}, p, ring());
  // Before any scan: only the ultrasonic sensors count, and they see nothing.
  EXPECT_EQ(check_command(p, sensors, {0.3, 0, 0}, 0.0).action, MonitorResult::Action::kFree);
  sensors.add_scan(1.0, std::vector<float>(360, 5.0f), -M_PI, 2 * M_PI / 360, 0.15, 12.0, 0, 0, 0);
  EXPECT_EQ(check_command(p, sensors, {0.3, 0, 0}, 1.4).action, MonitorResult::Action::kFree);
  const MonitorResult blind = check_command(p, sensors, {0.3, 0, 0}, 1.6);
  EXPECT_EQ(blind.action, MonitorResult::Action::kStop);
  EXPECT_EQ(blind.command.vx, 0.0);
  EXPECT_NE(blind.reason.find("blind"), std::string::npos) << blind.reason;
  EXPECT_EQ(check_command(p, sensors, {0, 0, 0}, 1.6).action, MonitorResult::Action::kFree);
  // A wall 0.25 m ahead: seen through check_command as through monitor_command.
  std::vector<float> wall(360, std::numeric_limits<float>::infinity());
  wall[180] = 0.25f;
  sensors.add_scan(2.0, wall, -M_PI, 2 * M_PI / 360, 0.15, 12.0, 0, 0, 0);
  EXPECT_EQ(check_command(p, sensors, {0.3, 0, 0}, 2.0).action, MonitorResult::Action::kStop);
}

// Scans that come but cannot be placed (no mount for their frame, or a refused one) see nothing,
// and once the scan timeout passes the lidar is lost as a silent one is, saying why; placed scans
// bring it back. A lidar never heard is not lost.
TEST(ObstacleSensors, ALidarWhoseScansCannotBePlacedIsLostAfterTheTimeout) {
  ObstacleSensors sensors({}, square_footprint(), ring());
  const mavi::Twist2D forward{0.2, 0, 0};
  EXPECT_FALSE(sensors.lidar_lost(100.0)) << "never heard";
  for (double t = 10.0; t < 10.65; t += 0.1) sensors.add_unplaced_scan(t, "laser", "no mount");
  EXPECT_TRUE(sensors.points(10.6).empty());
  EXPECT_FALSE(sensors.lidar_lost(10.5));
  EXPECT_TRUE(sensors.lidar_lost(10.6));
  EXPECT_EQ(sensors.lidar_lost_reason(10.6),
            "stop: scans in frame 'laser' cannot be placed in base_link (no mount): the base is "
            "blind");
  const MonitorResult stopped = check_command(CollisionMonitorParams{}, sensors, forward, 10.6);
  EXPECT_EQ(stopped.action, MonitorResult::Action::kStop);
  EXPECT_EQ(stopped.reason, sensors.lidar_lost_reason(10.6));
  EXPECT_EQ(check_command(CollisionMonitorParams{}, sensors, mavi::Twist2D{}, 10.6).action,
            MonitorResult::Action::kFree)
      << "standing still is never stopped";
  // A placed scan: the lidar is back.
  sensors.add_scan(10.7, {2.0f}, 0.0, 0.1, 0.15, 12.0, 0, 0, 0);
  EXPECT_FALSE(sensors.lidar_lost(10.7));
  EXPECT_EQ(check_command(CollisionMonitorParams{}, sensors, forward, 10.7).action,
            MonitorResult::Action::kFree);
  // Then unplaced again (its mount replaced by a tilted one): lost from the last placed scan.
  for (double t = 10.8; t < 11.35; t += 0.1) sensors.add_unplaced_scan(t, "laser", "tilted");
  EXPECT_FALSE(sensors.lidar_lost(11.1));
  EXPECT_TRUE(sensors.lidar_lost(11.3));
  EXPECT_NE(sensors.lidar_lost_reason(11.3).find("(tilted)"), std::string::npos);
  // And then silent: the silence is the reason.
  EXPECT_EQ(sensors.lidar_lost_reason(12.0),
            "stop: no scan for more than the scan timeout: the base is blind");
}
