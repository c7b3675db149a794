#include "mavi/collision_monitor/collision_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mavi::collision_monitor;

namespace {

// A straight wall across x = distance (base_link), points every 2 cm from y = −2 to 2.
std::vector<ObstaclePoint> wall_ahead(double distance) {
  std::vector<ObstaclePoint> w;
  for (double y = -2; y <= 2; y += 0.02) w.push_back({distance, y, "lidar"});
  return w;
}

// The figures below are worked out for a 0.42 m square footprint and a horizon of 1 s.
CollisionMonitorParams square_footprint() {
  CollisionMonitorParams p;
  p.half_length = p.half_width = 0.21;
  p.horizon_s = 1.0;
  return p;
}

}  // namespace

TEST(CollisionMonitor, FootprintDistanceIsSignedAndGrowsWithTheMargin) {
  CollisionMonitorParams p = square_footprint();
  EXPECT_NEAR(footprint_distance(p, 0, 1.0, 0.0), 0.79, 1e-12);
  EXPECT_NEAR(footprint_distance(p, 0.05, 1.0, 0.0), 0.74, 1e-12);
  EXPECT_NEAR(footprint_distance(p, 0, 0.0, 0.0), -0.21, 1e-12);
  EXPECT_NEAR(footprint_distance(p, 0, 0.31, 0.31), std::hypot(0.1, 0.1), 1e-12);
}

TEST(CollisionMonitor, FarObstaclesAndStandingStillLeaveTheCommandAlone) {
  CollisionMonitorParams p = square_footprint();
  const MonitorResult far = monitor_command(p, wall_ahead(3.0), {0.5, 0, 0});
  EXPECT_EQ(far.action, MonitorResult::Action::kFree);
  EXPECT_DOUBLE_EQ(far.command.vx, 0.5);
  EXPECT_TRUE(far.reason.empty());
  EXPECT_EQ(monitor_command(p, wall_ahead(0.22), {0, 0, 0}).action, MonitorResult::Action::kFree);
  // Driving along a wall 0.5 m to the side: no contact on the way.
  std::vector<ObstaclePoint> side;
  for (double x = -3; x <= 3; x += 0.02) side.push_back({x, 0.75, "lidar"});
  EXPECT_EQ(monitor_command(p, side, {0.5, 0, 0}).action, MonitorResult::Action::kFree);
}

TEST(CollisionMonitor, ApproachingAWallScalesTheCommandByTheTimeToContact) {
  CollisionMonitorParams p = square_footprint();
  // 0.9 m ahead: the stop zone (0.26 m) is reached after 0.64 m, 0.8 s at 0.8 m/s.
  const MonitorResult r = monitor_command(p, wall_ahead(0.9), {0.8, 0, 0});
  EXPECT_EQ(r.action, MonitorResult::Action::kSlow);
  EXPECT_NEAR(r.scale, 0.8, 0.02);
  EXPECT_NEAR(r.command.vx, 0.64, 0.02);
  EXPECT_NE(r.reason.find("lidar"), std::string::npos) << r.reason;
  // Within the slow margin the scale is capped.
  const MonitorResult close = monitor_command(p, wall_ahead(0.45), {0.1, 0, 0});
  EXPECT_LE(close.scale, p.slow_factor + 1e-12);
}

TEST(CollisionMonitor, AtTheStopZoneItStopsButLetsTheBaseBackAway) {
  CollisionMonitorParams p = square_footprint();
  const MonitorResult forward = monitor_command(p, wall_ahead(0.25), {0.3, 0, 0});
  EXPECT_EQ(forward.action, MonitorResult::Action::kStop);
  EXPECT_EQ(forward.command.vx, 0.0);
  EXPECT_NE(forward.reason.find("stop"), std::string::npos);
  const MonitorResult sideways = monitor_command(p, wall_ahead(0.25), {0.1, 0.3, 0});
  EXPECT_EQ(sideways.action, MonitorResult::Action::kStop)
      << "sliding along while still closing in";
  const MonitorResult back = monitor_command(p, wall_ahead(0.25), {-0.3, 0, 0});
  EXPECT_EQ(back.action, MonitorResult::Action::kSlow);
  EXPECT_LT(back.command.vx, 0.0);
}

TEST(CollisionMonitor, TurningOnTheSpotNextToAWallIsStoppedByTheCorners) {
  CollisionMonitorParams p = square_footprint();
  // 0.27 m ahead: clear of the square's side (0.21 + 0.05), not of its corners (0.30 + 0.05); at
  // 1 rad/s a corner is within the margin after 0.05 s, under the least scale (0.1 of the 1 s
  // horizon).
  EXPECT_EQ(monitor_command(p, wall_ahead(0.27), {0, 0, 1.0}).action, MonitorResult::Action::kStop);
  // 0.45 m: the turning corners (0.35 m with the margin) stay clear; only the slow zone counts.
  EXPECT_EQ(monitor_command(p, wall_ahead(0.45), {0, 0, 1.0}).action, MonitorResult::Action::kSlow);
}

TEST(CollisionMonitor, ACornerMovingAwayFromADoorFrameDiagonalToItIsNotStopped) {
  CollisionMonitorParams p = square_footprint();
  // A door frame's edge 0.03 m ahead of the front and 0.05 m right of the right side: 0.058 m from
  // the footprint's corner, outside the stop margin. Backing away to the right, the corner gets
  // further from it (although the right side comes level with it): the base may go. Driving
  // forward to the right, it would touch the frame.
  const std::vector<ObstaclePoint> frame{{0.24, -0.26, "lidar"}};
  EXPECT_GT(footprint_distance(p, 0, 0.24, -0.26), p.stop_margin);
  const MonitorResult away = monitor_command(p, frame, {-0.25, -0.15, 0});
  EXPECT_NE(away.action, MonitorResult::Action::kStop) << away.reason;
  EXPECT_GT(away.command.vx * -1, 0.0);
  EXPECT_EQ(monitor_command(p, frame, {0.25, -0.15, 0}).action, MonitorResult::Action::kStop);
}

TEST(CollisionMonitor, ANonFiniteCommandStops) {
  CollisionMonitorParams p = square_footprint();
  const MonitorResult r = monitor_command(p, {}, {std::numeric_limits<double>::quiet_NaN(), 0, 0});
  EXPECT_EQ(r.action, MonitorResult::Action::kStop);
  EXPECT_EQ(r.command.vx, 0.0);
}

TEST(CollisionMonitor, ATeleopCommandDrivingIntoAWallStopsShortOfItWithoutContact) {
  // The base at 100 Hz, following the monitored command exactly, from 2 m away at 0.5 m/s.
  CollisionMonitorParams p = square_footprint();
  double x = 0, travelled_last_second = 0;
  const double wall = 2.0;
  for (int k = 0; k < 1500; ++k) {
    const MonitorResult r = monitor_command(p, wall_ahead(wall - x), {0.5, 0, 0});
    x += r.command.vx * 0.01;
    if (k >= 1400) travelled_last_second += r.command.vx * 0.01;
  }
  const double gap = wall - x - p.half_length;
  EXPECT_GT(gap, p.stop_margin - 1e-9) << "the footprint entered the stop zone";
  EXPECT_LT(gap, p.stop_margin + 0.1) << "stopped needlessly far";
  EXPECT_LT(travelled_last_second, 0.005) << "still creeping";
  p.half_length = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}
