#include "mavi/planner/path_follower.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mavi;
using namespace mavi::planner;

namespace {

// The base follows its command exactly (a holonomic kinematic model) at 50 Hz.
struct FollowRun {
  Pose2D pose;
  double max_cross_track = 0, max_speed = 0, max_accel = 0, time = 0;
  bool reached = false;
};

FollowRun follow(PathFollower& f, Pose2D start, double seconds) {
  FollowRun run;
  run.pose = start;
  const double dt = 0.02;
  Twist2D last;
  for (double t = 0; t < seconds; t += dt) {
    const FollowerOutput o = f.step(run.pose, dt);
    if (o.reached) {
      run.reached = true;
      run.time = t;
      break;
    }
    run.max_cross_track = std::max(run.max_cross_track, o.cross_track);
    run.max_speed = std::max(run.max_speed, std::hypot(o.command.vx, o.command.vy));
    run.max_accel =
        std::max(run.max_accel, std::hypot(o.command.vx - last.vx, o.command.vy - last.vy) / dt);
    last = o.command;
    const double c = std::cos(run.pose.yaw), s = std::sin(run.pose.yaw);
    run.pose.x += (c * o.command.vx - s * o.command.vy) * dt;
    run.pose.y += (s * o.command.vx + c * o.command.vy) * dt;
    run.pose.yaw += o.command.wz * dt;
  }
  return run;
}

std::vector<Pose2D> l_path() {
  std::vector<Pose2D> p;
  for (double x = 0; x <= 3.0 + 1e-9; x += 0.1) p.push_back({x, 0, 0});
  for (double y = 0.1; y <= 2.0 + 1e-9; y += 0.1) p.push_back({3.0, y, M_PI / 2});
  return p;
}

}  // namespace

TEST(PathFollower, FollowsAnLShapedPathWithinItsLimitsAndStopsAtTheGoal) {
  FollowerParams params;
  PathFollower f(params);
  f.set_path(l_path());
  const FollowRun run = follow(f, {0, 0, 0}, 40);
  ASSERT_TRUE(run.reached);
  EXPECT_NEAR(run.pose.x, 3.0, params.goal_tolerance_xy);
  EXPECT_NEAR(run.pose.y, 2.0, params.goal_tolerance_xy);
  EXPECT_NEAR(run.pose.yaw, M_PI / 2, params.goal_tolerance_yaw);
  EXPECT_LT(run.max_cross_track, 0.25);  // the corner is cut by less than the look-ahead
  EXPECT_LE(run.max_speed, params.max_speed + 1e-9);
  EXPECT_LE(run.max_accel, params.max_acceleration * std::sqrt(2.0) + 1e-6);  // per axis
  EXPECT_LT(run.time, 25.0);  // 5 m at ≤ 0.4 m/s, slowing for the corner and the goal
}

TEST(PathFollower, AStartOffThePathComesBackOntoIt) {
  PathFollower f(FollowerParams{});
  std::vector<Pose2D> line;
  for (double x = 0; x <= 4.0 + 1e-9; x += 0.2) line.push_back({x, 0, 0});
  f.set_path(line);
  const FollowRun run = follow(f, {0, 0.4, 0.5}, 40);
  EXPECT_TRUE(run.reached);
  EXPECT_NEAR(run.pose.y, 0.0, 0.08);
}

TEST(PathFollower, SlowsDownTowardsTheGoal) {
  PathFollower f(FollowerParams{});
  f.set_path({{0, 0, 0}, {2, 0, 0}});
  Pose2D pose{0, 0, 0};
  // Driven along at the commanded speed: 0.2 m before the goal it goes at most √(2·0.5·0.2).
  double speed_at_02 = -1;
  for (int k = 0; k < 1000; ++k) {
    const FollowerOutput o = f.step(pose, 0.02);
    if (o.reached) break;
    if (speed_at_02 < 0 && pose.x > 1.8) speed_at_02 = o.command.vx;
    pose.x += o.command.vx * 0.02;
  }
  EXPECT_GT(speed_at_02, 0.0);
  EXPECT_LE(speed_at_02, std::sqrt(2 * 0.5 * 0.2) + 0.01);
}

TEST(PathFollower, BadInputGivesNoMotion) {
  PathFollower f(FollowerParams{});
  EXPECT_THROW(f.set_path({{0, std::numeric_limits<double>::quiet_NaN(), 0}}),
               std::invalid_argument);
  f.set_path({{0, 0, 0}, {1, 0, 0}});
  const FollowerOutput o = f.step({std::numeric_limits<double>::quiet_NaN(), 0, 0}, 0.02);
  EXPECT_EQ(o.command.vx, 0.0);
  EXPECT_EQ(o.command.wz, 0.0);
  FollowerParams bad;
  bad.max_speed = -1;
  EXPECT_THROW(PathFollower{bad}, std::invalid_argument);
}

TEST(PathFollower, FeedbackOnTheOffsetCutsTheCornerLessThanPurePursuit) {
  FollowerParams pursuit;
  pursuit.cross_track_gain = 0;
  PathFollower plain(pursuit), tracked(FollowerParams{});
  plain.set_path(l_path());
  tracked.set_path(l_path());
  const FollowRun a = follow(plain, {0, 0, 0}, 40), b = follow(tracked, {0, 0, 0}, 40);
  ASSERT_TRUE(a.reached);
  ASSERT_TRUE(b.reached);
  EXPECT_LT(b.max_cross_track, 0.6 * a.max_cross_track)
      << a.max_cross_track << " against " << b.max_cross_track;
}

TEST(PathFollower, ThePathsSpeedLimitsHoldTheBaseWhereTheyAreLow) {
  // Along x, with 0.1 m/s allowed from x = 1.0 to 1.6 (a door) and the default 0.4 elsewhere.
  std::vector<Pose2D> path;
  std::vector<double> limits;
  for (double x = 0; x <= 3.0 + 1e-9; x += 0.05) {
    path.push_back({x, 0, 0});
    limits.push_back(x >= 1.0 - 1e-9 && x <= 1.6 + 1e-9 ? 0.1 : 10.0);
  }
  PathFollower f(FollowerParams{});
  f.set_path(path, limits);
  Pose2D pose{0, 0, 0};
  double fastest_in_door = 0, fastest = 0;
  for (int k = 0; k < 3000 && pose.x < 2.9; ++k) {
    const FollowerOutput o = f.step(pose, 0.02);
    const double v = std::hypot(o.command.vx, o.command.vy);
    if (pose.x > 1.0 && pose.x < 1.6) fastest_in_door = std::max(fastest_in_door, v);
    fastest = std::max(fastest, v);
    pose.x += o.command.vx * 0.02;
  }
  EXPECT_LE(fastest_in_door, 0.1 + 1e-9);
  EXPECT_GT(fastest, 0.35) << "elsewhere the follower's own limit";
  EXPECT_THROW(f.set_path(path, {0.1, 0.2}), std::invalid_argument) << "one limit per pose";
  EXPECT_THROW(f.set_path(path, std::vector<double>(path.size(), NAN)), std::invalid_argument);
}

TEST(PathFollower, FarOffThePathItGoesBackOntoItBeforeGoingOn) {
  std::vector<Pose2D> path;
  for (double x = 0; x <= 3.0 + 1e-9; x += 0.05) path.push_back({x, 0, 0});
  FollowerParams params;
  PathFollower f(params);
  f.set_path(path);
  // 0.07 m to the left of the path (beyond cross_track_hold), standing: straight back, no speed
  // along the path; 0.03 m off: on along it, and back.
  Twist2D c{};
  for (int k = 0; k < 50; ++k) c = f.step({1.0, 0.07, 0}, 0.02).command;
  EXPECT_NEAR(c.vx, 0.0, 1e-9);
  EXPECT_LT(c.vy, -0.1);
  f.set_path(path);
  for (int k = 0; k < 50; ++k) c = f.step({1.0, 0.03, 0}, 0.02).command;
  EXPECT_GT(c.vx, 0.1);
  EXPECT_LT(c.vy, 0.0);
}
