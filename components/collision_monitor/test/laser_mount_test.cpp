#include "mavi/collision_monitor/laser_mount.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mavi::collision_monitor;

namespace {

Eigen::Isometry3d pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

}  // namespace

TEST(LaserMount, ALevelLaserIsItsPositionAndYawInThePlane) {
  const auto m = planar_laser_mount(pose(0.15, -0.02, 0.30, 0, 0, 0.4));
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->x, 0.15, 1e-12);
  EXPECT_NEAR(m->y, -0.02, 1e-12);
  EXPECT_NEAR(m->yaw, 0.4, 1e-12);
  EXPECT_NEAR(laser_tilt(pose(0, 0, 0, 0, 0, 0.4)), 0.0, 1e-12);
  // Within the tolerance (half a degree): placed as if level.
  EXPECT_TRUE(planar_laser_mount(pose(0, 0, 0, 0.005, -0.005, 0)));
}

// Upside down, a beam at +a would land at −a in the plane: refused, as a laser leaning 0.1 rad in
// roll or pitch (its scan sweeps the floor 3 m away) is.
TEST(LaserMount, ATiltedOrUpsideDownLaserIsRefused) {
  EXPECT_FALSE(planar_laser_mount(pose(0.15, 0, 0.3, M_PI, 0, 0)));
  EXPECT_NEAR(laser_tilt(pose(0, 0, 0, M_PI, 0, 0)), M_PI, 1e-9);
  EXPECT_FALSE(planar_laser_mount(pose(0, 0, 0, 0.1, 0, 0)));
  EXPECT_FALSE(planar_laser_mount(pose(0, 0, 0, 0, -0.1, 0)));
  EXPECT_NEAR(laser_tilt(pose(0, 0, 0, 0, -0.1, 1.0)), 0.1, 1e-12);
  EXPECT_FALSE(planar_laser_mount(pose(0, 0, 0, 0, 0.02, 0))) << "just past 1 degree";
  // Roll and pitch lean together: 0.013 rad each is 0.018 rad off the vertical.
  EXPECT_NEAR(laser_tilt(pose(0, 0, 0, 0.013, 0.013, 0)), std::hypot(0.013, 0.013), 1e-5);
  EXPECT_FALSE(planar_laser_mount(pose(0, 0, 0, 0.013, 0.013, 0)));
}

// What counts is the composed mount: a bracket hung upside down holding the laser upside down
// again leaves it level.
TEST(LaserMount, TheComposedMountIsWhatCounts) {
  const Eigen::Isometry3d bracket = pose(0.1, 0, 0.4, M_PI, 0, 0);
  const Eigen::Isometry3d laser = pose(0.05, 0, 0.1, M_PI, 0, M_PI / 2);
  EXPECT_FALSE(planar_laser_mount(bracket));
  const auto m = planar_laser_mount(bracket * laser);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->x, 0.15, 1e-12);
  EXPECT_NEAR(m->y, 0.0, 1e-12);
  // Yaw π/2 about the bracket's z, which points down: −π/2 seen from above.
  EXPECT_NEAR(m->yaw, -M_PI / 2, 1e-12);
}
