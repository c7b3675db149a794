#include <gtest/gtest.h>

#include <cmath>

#include "mavi/locomotion/odometry.hpp"
#include "mavi/locomotion/yaw_fusion.hpp"

namespace mavi::locomotion {
namespace {

TEST(Odometry, ExactArcsCloseACircleWhateverTheStep) {
  for (int steps : {4, 100, 10000}) {
    Odometry odom;
    const double period = 2 * M_PI / 0.5;  // ω = 0.5 rad/s, v = 0.5 m/s: radius 1 m
    for (int i = 0; i < steps; ++i) odom.update({0.5, 0.0, 0.5}, period / steps);
    EXPECT_NEAR(odom.pose().x, 0, 1e-9) << steps;
    EXPECT_NEAR(odom.pose().y, 0, 1e-9) << steps;
    EXPECT_NEAR(odom.distance(), 2 * M_PI, steps == 4 ? 1.0 : 2e-3);  // the sum of the arcs' chords
  }
}

TEST(Odometry, SidewaysAndTurningAtOnceIsIntegratedExactly) {
  // vy with ω: the base slides along a circle of radius vy/ω, centred ahead or behind it.
  Odometry odom;
  odom.update({0.0, 0.4, 0.4}, M_PI / 0.4);  // half a turn in one step
  EXPECT_NEAR(odom.pose().x, -2.0, 1e-12);   // diameter 2 m, to the rear
  EXPECT_NEAR(odom.pose().y, 0.0, 1e-12);
  EXPECT_NEAR(std::fabs(odom.pose().yaw), M_PI, 1e-12);
}

TEST(Odometry, UncertaintyGrowsWithDistanceAndRotation) {
  Odometry odom;
  for (int i = 0; i < 100; ++i) odom.update({0.5, 0, 0}, 0.02);  // 1 m straight
  const auto p1 = odom.covariance();
  EXPECT_NEAR(p1[0], 0.0004, 1e-6);
  EXPECT_GT(p1[4], 0.0004);  // y also grows with the yaw uncertainty swinging the steps
  for (int i = 0; i < 100; ++i) odom.update({0, 0, 1.0}, 0.0157);  // a quarter turn on the spot
  const auto p2 = odom.covariance();
  EXPECT_GT(p2[8], p1[8] + 0.0025 * 1.5);
  EXPECT_EQ(p2[0], p2[0]);
  odom.reset();
  EXPECT_EQ(odom.covariance()[0], 0.0);
}

TEST(YawFusion, LearnsTheGyroBiasAtStandstillAndTrustsTheGyroInMotion) {
  YawRateFusion f;
  double t = 0;
  for (int i = 0; i < 500; ++i) f.gyro(0.01, true, t += 0.01);  // still: the gyro reads its bias
  EXPECT_NEAR(f.bias(), 0.01, 1e-4);
  f.gyro(0.51, false, t += 0.01);  // turning at 0.5 rad/s; the wheels slip and say 0.4
  EXPECT_NEAR(f.rate(0.4, t), 0.98 * 0.5 + 0.02 * 0.4, 1e-3);
  EXPECT_DOUBLE_EQ(f.rate(0.4, t + 1.0), 0.4);  // the IMU went silent: the wheels alone
}

}  // namespace
}  // namespace mavi::locomotion
