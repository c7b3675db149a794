#include "mavi/mapping/rbpf_slam.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "mavi/mapping/carmen_log.hpp"
#include "mavi/mapping/relation_metric.hpp"
#include "mavi/mapping/slam_params_io.hpp"
#include "synthetic_world.hpp"

using namespace mavi;
using namespace mavi::mapping;
using namespace mavi::mapping::testing;

namespace {

std::vector<Pose2D> run_slam(const SyntheticRun& run, std::uint64_t seed, int threads,
                             const SlamParams& params = {}) {
  RbpfSlam slam(params, seed, threads);
  slam.set_initial_pose(run.truth.front());
  for (const ScanInput& s : run.scans) slam.add_scan(s);
  return slam.trajectory();
}

double position_error(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

TEST(RbpfSlam, ClosesTheLoopOfTheSyntheticWorldAndItsMapMatchesTheWalls) {
  const auto world = loop_world();
  const SyntheticRun run = simulate(world, loop_path(), 7);
  // The odometry really is off: by the end it is far from the truth.
  const Pose2D odom_end =
      compose(run.truth.front(), between(run.scans.front().odom, run.scans.back().odom));
  ASSERT_GT(position_error(odom_end, run.truth.back()), 0.5);

  SlamParams params;
  params.particles = 20;
  RbpfSlam slam(params, 3, 2);
  slam.set_initial_pose(run.truth.front());
  for (const ScanInput& s : run.scans) slam.add_scan(s);
  const std::vector<Pose2D> poses = slam.trajectory();
  ASSERT_EQ(poses.size(), run.truth.size());
  double worst = 0, worst_heading = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    worst = std::max(worst, position_error(poses[i], run.truth[i]));
    worst_heading = std::max(worst_heading, std::abs(wrap_angle(poses[i].yaw - run.truth[i].yaw)));
  }
  EXPECT_LT(worst, 0.10);
  EXPECT_LT(worst_heading, 1.5 * M_PI / 180);
  // The loop closed: the last quarter, driven again over the start, lies on the first.
  EXPECT_LT(position_error(poses.back(), run.truth.back()), 0.05);

  // Points along every wall are occupied in the map, within a cell.
  const OccupancyGrid grid = slam.map();
  int checked = 0, occupied = 0;
  for (const Segment& s : world) {
    const double length = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
    for (double u = 0.05; u < length - 0.05; u += 0.1) {
      const double x = s.x0 + (s.x1 - s.x0) * u / length, y = s.y0 + (s.y1 - s.y0) * u / length;
      const int ix = static_cast<int>(std::floor((x - grid.origin_x) / grid.resolution));
      const int iy = static_cast<int>(std::floor((y - grid.origin_y) / grid.resolution));
      bool hit = false, seen = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (ix + dx >= 0 && iy + dy >= 0 && ix + dx < grid.width && iy + dy < grid.height) {
            hit |= grid.at(ix + dx, iy + dy) == 100;
            seen |= grid.at(ix + dx, iy + dy) >= 0;
          }
      if (!seen) continue;  // a wall face the laser never saw (the far side of a pillar)
      ++checked;
      occupied += hit ? 1 : 0;
    }
  }
  ASSERT_GT(checked, 500);
  EXPECT_GT(static_cast<double>(occupied) / checked, 0.97) << occupied << " of " << checked;
  // The inside of the corridor is free.
  const int cx = static_cast<int>((10 - grid.origin_x) / grid.resolution),
            cy = static_cast<int>((1.5 - grid.origin_y) / grid.resolution);
  EXPECT_EQ(grid.at(cx, cy), 0);
}

TEST(RbpfSlam, ARunRepeatsForItsSeedWhateverTheThreadCount) {
  const SyntheticRun run = simulate(loop_world(), loop_path(), 11);
  SyntheticRun part = run;
  part.scans.resize(250);
  part.truth.resize(250);
  SlamParams params;
  params.particles = 8;
  const auto one = run_slam(part, 5, 1, params), two = run_slam(part, 5, 2, params),
             again = run_slam(part, 5, 2, params);
  const auto other = run_slam(part, 6, 2, params);
  ASSERT_EQ(one.size(), two.size());
  bool differs = false;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].x, two[i].x);
    EXPECT_EQ(one[i].yaw, two[i].yaw);
    EXPECT_EQ(two[i].y, again[i].y);
    differs |= other[i].x != two[i].x;
  }
  EXPECT_TRUE(differs) << "another seed gave the same run: the seed is not used";
}

TEST(RbpfSlam, EveryScanGetsAPoseAndOnlyMotionUpdates) {
  const SyntheticRun run = simulate(loop_world(), loop_path(), 3);
  SlamParams params;
  params.particles = 4;
  RbpfSlam slam(params, 1, 1);
  slam.set_initial_pose(run.truth.front());
  for (int k = 0; k < 5; ++k)
    EXPECT_EQ(slam.add_scan(run.scans.front()).updated, k == 0);  // standing still
  std::size_t updates = 0;
  for (std::size_t i = 1; i < 60; ++i) updates += slam.add_scan(run.scans[i]).updated ? 1 : 0;
  EXPECT_EQ(slam.trajectory().size(), 64u);
  // 59 steps of 0.1 m with updates every 0.2 m: 30 if the steps (the laser odometry's) are a hair
  // over 0.1 m, 20 if a hair under.
  EXPECT_GE(updates, 19u);
  EXPECT_LE(updates, 31u);
}

TEST(RbpfSlam, AScanThatCannotBeUsedIsRefusedAndChangesNothing) {
  const SyntheticRun run = simulate(loop_world(), loop_path(), 3);
  SlamParams params;
  params.particles = 4;
  RbpfSlam slam(params, 1, 1);
  slam.add_scan(run.scans[0]);
  ScanInput bad = run.scans[5];
  bad.odom.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(slam.add_scan(bad), std::invalid_argument);
  bad = run.scans[5];
  bad.ranges.clear();
  EXPECT_THROW(slam.add_scan(bad), std::invalid_argument);
  bad = run.scans[5];
  bad.angle_increment = 0.1;  // 360 beams of 0.1 rad: more than a turn
  EXPECT_THROW(slam.add_scan(bad), std::invalid_argument);
  EXPECT_EQ(slam.stats().scans, 1u);
  EXPECT_EQ(slam.trajectory().size(), 1u);
  const PoseEstimate e = slam.add_scan(run.scans[1]);
  EXPECT_TRUE(is_finite(e.pose));
  EXPECT_TRUE(e.covariance.allFinite());
}

TEST(RbpfSlam, ABeamWithoutAReturnClearsAsFarAsTheSensorReachesWhenAsked) {
  // One scan, every beam without a return (+inf) but one wall straight behind: a long corridor
  // whose end is beyond the lidar's 12 m.
  ScanInput scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2 * M_PI / 360;
  scan.max_range = 12.0;
  scan.ranges.assign(360, std::numeric_limits<float>::infinity());
  scan.ranges[0] = 2.0f;  // the beam at −π
  for (const bool clear : {false, true}) {
    SlamParams params;
    params.particles = 1;
    params.clear_on_no_return = clear;
    RbpfSlam slam(params, 1, 1);
    slam.set_initial_pose({20.0, 20.0, 0.0});
    slam.add_scan(scan);
    const TiledMap& map = slam.best_map();
    const auto cell = [&](double x, double y) {
      return map.counts(static_cast<int>(std::floor(x / params.resolution)),
                        static_cast<int>(std::floor(y / params.resolution)));
    };
    EXPECT_EQ(cell(19.0, 20.01).first, 0) << "the wall's beam crosses free cells";
    EXPECT_GT(cell(19.0, 20.01).second, 0);
    EXPECT_EQ(cell(25.0, 20.01).second > 0, clear)
        << "straight ahead, 5 m: seen only when no return clears";
    EXPECT_EQ(cell(25.0, 20.01).first, 0) << "no return is never a hit";
    EXPECT_EQ(cell(33.0, 20.01).second, 0) << "beyond the lidar's 12 m nothing is known";
  }
}

TEST(RbpfSlam, LocalizesInAFixedMap) {
  const auto world = loop_world();
  const SyntheticRun run = simulate(world, loop_path(), 9);
  SlamParams params;
  params.particles = 10;
  // The map: a first run's.
  RbpfSlam mapper(params, 2, 2);
  mapper.set_initial_pose(run.truth.front());
  for (const ScanInput& s : run.scans) mapper.add_scan(s);
  const OccupancyGrid map = mapper.map();

  RbpfSlam localizer(params, 4, 2);
  const Pose2D start = run.truth[300];
  localizer.localize_in(map, Pose2D{start.x + 0.15, start.y - 0.1, start.yaw + 0.05},
                        Eigen::Vector3d(0.1, 0.1, 0.05));
  EXPECT_TRUE(localizer.localizing());
  PoseEstimate e;
  for (std::size_t i = 300; i < 500; ++i) e = localizer.add_scan(run.scans[i]);
  EXPECT_LT(position_error(e.pose, run.truth[499]), 0.05);
  EXPECT_LT(std::abs(wrap_angle(e.pose.yaw - run.truth[499].yaw)), 0.02);
  // The map stayed as it was loaded.
  EXPECT_EQ(localizer.map().data, [&] {
    RbpfSlam fresh(params, 4, 1);
    fresh.localize_in(map, start, Eigen::Vector3d::Zero());
    return fresh.map().data;
  }());
}

TEST(RbpfSlam, InAMapOfSolidCellsTheRangeOffsetTakesOutTheHalfCellPull) {
  // A corridor's closed end drawn with solid cells (as the simulator's world is): walls of one
  // cell along y = 0 and y = 2 and across x = 0, open to the east. The lidar's rays end on the
  // cells' edges (y = 0.05, y = 1.95, x = 0.05). Along x only the end wall constrains the pose,
  // and the matcher pulls its end points to the cells' centres, half a cell into the wall.
  OccupancyGrid grid;
  grid.resolution = 0.05;
  grid.width = 160;
  grid.height = 40;
  grid.data.assign(static_cast<std::size_t>(grid.width * grid.height), 0);
  for (int ix = 0; ix < grid.width; ++ix)
    grid.data[static_cast<std::size_t>(ix)] =
        grid.data[static_cast<std::size_t>(39 * grid.width + ix)] = 100;
  for (int iy = 0; iy < grid.height; ++iy)
    grid.data[static_cast<std::size_t>(iy * grid.width)] = 100;
  std::vector<Segment> surfaces;
  surfaces.push_back({0.05, 0.05, 100, 0.05});
  surfaces.push_back({0.05, 1.95, 100, 1.95});
  surfaces.push_back({0.05, 0.05, 0.05, 1.95});
  const Pose2D truth{1.5, 1.0, 0.0};
  ScanInput scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2 * M_PI / 360;
  scan.max_range = 12.0;
  for (int i = 0; i < 360; ++i) {
    const double r =
        cast(surfaces, truth.x, truth.y, scan.angle_min + i * scan.angle_increment, scan.max_range);
    scan.ranges.push_back(r < scan.max_range ? static_cast<float>(r)
                                             : std::numeric_limits<float>::infinity());
  }
  double error[2];
  for (const double offset : {0.0, 0.025}) {
    SlamParams params;
    params.particles = 10;
    params.linear_update = params.angular_update = 0;  // every scan an update, as localization.yaml
    params.match_range_offset = offset;
    RbpfSlam slam(params, 5, 1);
    slam.localize_in(grid, truth, Eigen::Vector3d::Zero());
    PoseEstimate e;
    for (int k = 0; k < 50; ++k) {
      scan.stamp = 0.1 * k;
      e = slam.add_scan(scan);
    }
    error[offset > 0 ? 1 : 0] = position_error(e.pose, truth);
  }
  EXPECT_GT(error[0], 0.01) << "the half-cell pull, without the offset";
  EXPECT_LT(error[1], 0.5 * error[0]) << "without " << error[0] << " m, with " << error[1] << " m";
}

TEST(RbpfSlam, TheIntelLogsFirstSixHundredScansStayWithinTheirRelations) {
  const CarmenLog log = read_carmen_log(MAVI_SOURCE_DIR "/tests/data/intel_first600.clf");
  const std::vector<Relation> relations =
      read_relations(MAVI_SOURCE_DIR "/tests/data/intel_first600.relations");
  ASSERT_EQ(log.scans.size(), 600u);
  RbpfSlam slam(SlamParams{}, 1, 2);
  for (const LaserReading& r : log.scans)
    slam.add_scan(ScanInput{r.stamp, r.odom, r.laser_offset, r.angle_min, r.angle_increment,
                            r.max_range, r.ranges});
  const std::vector<Pose2D> poses = slam.trajectory();
  std::vector<StampedPose> trajectory, odometry;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    trajectory.push_back({log.scans[i].stamp, poses[i]});
    odometry.push_back({log.scans[i].stamp, log.scans[i].odom});
  }
  const RelationError e = relation_error(trajectory, relations),
                      raw = relation_error(odometry, relations);
  EXPECT_EQ(e.unmatched, 0u);
  EXPECT_GE(e.used, 40u);
  // Measured: 0.018 m, against 0.009 m for the odometry, which is good over this first slice
  // (the robot mostly turns on the spot); the bound catches a filter that loses its way.
  EXPECT_LT(e.trans_mean_m, 0.03) << "odometry: " << raw.trans_mean_m;
  EXPECT_LT(e.rot_mean_deg, 1.0) << "odometry: " << raw.rot_mean_deg;
}

TEST(SlamParamsIo, NamesAreCheckedAndValuesMustBeNumbers) {
  SlamParams p;
  set_slam_param(p, "particles", "12");
  set_slam_param(p, "linear_update", "0.5");
  set_slam_param(p, "clear_on_no_return", "true");
  EXPECT_EQ(p.particles, 12);
  EXPECT_DOUBLE_EQ(p.linear_update, 0.5);
  EXPECT_TRUE(p.clear_on_no_return);
  try {
    set_slam_param(p, "particels", "12");
    FAIL() << "a misspelt name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particels"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("particles"),
              std::string::npos);  // the known names are listed
  }
  EXPECT_THROW(set_slam_param(p, "particles", "12.5"), std::invalid_argument);
  EXPECT_THROW(set_slam_param(p, "resolution", "abc"), std::invalid_argument);
  EXPECT_THROW(set_slam_param(p, "resolution", "nan"), std::invalid_argument);
  p.resolution = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_THROW(RbpfSlam(p, 1, 1), std::invalid_argument);
}
