#include "mavi/mapping/laser_odometry.hpp"

#include <gtest/gtest.h>

#include "mavi/mapping/slam_params_io.hpp"
#include "synthetic_world.hpp"

using namespace mavi;
using namespace mavi::mapping;
using namespace mavi::mapping::testing;

namespace {

// Along the loop world's corridor 1 m, a turn in place of 0.15 rad a scan for 20 scans (a fast
// turn, as in the CSAIL log), then 0.8 m on.
std::vector<Pose2D> turn_path() {
  std::vector<Pose2D> path;
  Pose2D p{1.5, 1.5, 0};
  path.push_back(p);
  for (int i = 0; i < 10; ++i) path.push_back(p = compose(p, Pose2D{0.1, 0, 0}));
  for (int i = 0; i < 20; ++i) path.push_back(p = compose(p, Pose2D{0, 0, 0.15}));
  for (int i = 0; i < 8; ++i) path.push_back(p = compose(p, Pose2D{0.1, 0, 0}));
  return path;
}

// Exact odometry (the truth), so that only what a test changes in it is wrong.
SyntheticRun exact_run(const std::vector<Pose2D>& path) {
  SyntheticRun run = simulate(loop_world(), path, 5);
  for (std::size_t i = 0; i < path.size(); ++i) run.scans[i].odom = path[i];
  return run;
}

std::vector<Pose2D> run_odometry(const SyntheticRun& run, LaserOdometry& odometry) {
  std::vector<Pose2D> poses;
  for (const ScanInput& s : run.scans)
    poses.push_back(odometry.add(s, scan_points(s, BeamLimits{}, 360)));
  return poses;
}

double heading_error(const Pose2D& a, const Pose2D& b) {
  return std::abs(wrap_angle(a.yaw - b.yaw));
}

}  // namespace

TEST(LaserOdometry, FollowsTheLaserWhereTheOdometryStallsAndWhereOneOfItsStepsIsWrong) {
  const std::vector<Pose2D> path = turn_path();
  SyntheticRun run = exact_run(path);
  // In the turn the odometry stands still for four scans (14 → 18) and catches up at 19; at 24 one
  // step carries 0.4 rad that the robot did not turn, and the odometry's heading stays off by it.
  for (int i = 15; i <= 18; ++i) run.scans[i].odom = path[14];
  const Pose2D glitch{0, 0, 0.4};
  for (std::size_t i = 24; i < path.size(); ++i)
    run.scans[i].odom = compose(path[23], compose(glitch, between(path[23], path[i])));
  ASSERT_GT(heading_error(run.scans.back().odom, path.back()), 0.39);

  LaserOdometry odometry(LaserOdometryParams{}, MatcherParams{}, 0.05, BeamLimits{});
  const std::vector<Pose2D> poses = run_odometry(run, odometry);
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_LT(std::hypot(poses[i].x - path[i].x, poses[i].y - path[i].y), 0.03) << "scan " << i;
    EXPECT_LT(heading_error(poses[i], path[i]), 1.0 * M_PI / 180) << "scan " << i;
  }
  EXPECT_GE(odometry.corrected(), 5u);  // the stalled scans, the catch-up and the glitch at least
  EXPECT_EQ(odometry.rejected(), 0u);
}

TEST(LaserOdometry, AnOdometryTheScanCannotClearlyImproveOnStandsAsItIs) {
  const std::vector<Pose2D> path = turn_path();
  const SyntheticRun run = exact_run(path);
  LaserOdometry odometry(LaserOdometryParams{}, MatcherParams{}, 0.05, BeamLimits{});
  const std::vector<Pose2D> poses = run_odometry(run, odometry);
  // With 1 cm of range noise a match seldom looks 10 % better than the truth (once in these 39
  // scans, by 1 cm), and then not by much: always taking the match moves the pose at every scan.
  EXPECT_LE(odometry.corrected(), 2u);
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_LT(std::hypot(poses[i].x - path[i].x, poses[i].y - path[i].y), 0.02) << "scan " << i;
    EXPECT_LT(heading_error(poses[i], path[i]), 0.5 * M_PI / 180) << "scan " << i;
  }
  LaserOdometryParams always;
  always.min_gain = 0;
  LaserOdometry greedy(always, MatcherParams{}, 0.05, BeamLimits{});
  run_odometry(run, greedy);
  EXPECT_GT(greedy.corrected(), 10u);
}

TEST(LaserOdometry, OffOrWithTooFewPointsTheOdometryIsTakenAsItIs) {
  const std::vector<Pose2D> path = turn_path();
  SyntheticRun run = exact_run(path);
  for (int i = 15; i <= 18; ++i) run.scans[i].odom = path[14];
  LaserOdometryParams off;
  off.enabled = false;
  LaserOdometry plain(off, MatcherParams{}, 0.05, BeamLimits{});
  const std::vector<Pose2D> poses = run_odometry(run, plain);
  for (std::size_t i = 0; i < path.size(); ++i)
    EXPECT_NEAR(poses[i].yaw, run.scans[i].odom.yaw, 1e-9);

  LaserOdometry odometry(LaserOdometryParams{}, MatcherParams{}, 0.05, BeamLimits{});
  odometry.add(run.scans[0], scan_points(run.scans[0], BeamLimits{}, 360));
  const std::vector<ScanPoint> few(5, ScanPoint{1.0, 0.0});
  const Pose2D p = odometry.add(run.scans[1], few);
  EXPECT_NEAR(p.x, run.scans[1].odom.x, 1e-9);
  EXPECT_EQ(odometry.corrected(), 0u);
}

TEST(LaserOdometry, ItsParametersAreCheckedByName) {
  SlamParams p;
  set_slam_param(p, "laser_odometry", "false");
  set_slam_param(p, "odometry_min_gain", "0.2");
  EXPECT_FALSE(p.odometry.enabled);
  EXPECT_DOUBLE_EQ(p.odometry.min_gain, 0.2);
  EXPECT_THROW(set_slam_param(p, "odometry_submap_scans", "2.5"), std::invalid_argument);
  p.odometry.min_gain = 1.0;
  try {
    p.validate();
    FAIL() << "a min_gain of 1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odometry_min_gain"), std::string::npos);
  }
  p.odometry.min_gain = 0.1;
  p.odometry.submap_scans = 1;
  EXPECT_THROW(LaserOdometry(p.odometry, p.matcher, 0.05, BeamLimits{}), std::invalid_argument);
}
