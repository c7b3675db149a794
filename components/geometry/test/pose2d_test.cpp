#include "mavi/geometry/pose2d.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace mavi {
namespace {

void expect_pose_near(const Pose2D& a, const Pose2D& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(wrap_angle(a.yaw - b.yaw), 0.0, tol);
}

TEST(WrapAngle, BringsEveryAngleIntoMinusPiExclusivePiInclusive) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);  // one representation of the half turn
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * M_PI + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(-2 * M_PI - 0.25), -0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(1000.0), 1000.0 - 159 * 2 * M_PI, 1e-9);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> any(-100, 100);
  for (int i = 0; i < 1000; ++i) {
    const double a = any(rng), w = wrap_angle(a);
    EXPECT_GT(w, -M_PI);
    EXPECT_LE(w, M_PI);
    EXPECT_NEAR(std::remainder(a - w, 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(WrapAngle, PassesNaNThrough) { EXPECT_TRUE(std::isnan(wrap_angle(std::nan("")))); }

TEST(Pose2D, DefaultsToTheOriginAndComparesByValue) {
  EXPECT_EQ(Pose2D{}, (Pose2D{0, 0, 0}));
  EXPECT_NE((Pose2D{1, 2, 3}), (Pose2D{1, 2, 3.5}));
  EXPECT_EQ(Twist2D{}, (Twist2D{0, 0, 0}));
  EXPECT_NE((Twist2D{1, 2, 3}), (Twist2D{1, 0, 3}));
}

TEST(Pose2D, ComposeExpressesTheSecondPoseInTheFirstsFrame) {
  // A robot at (1, 2) facing +y; a point 1 m ahead and 0.5 m to its left, turned a further 90°.
  const Pose2D p = compose({1, 2, M_PI / 2}, {1, 0.5, M_PI / 2});
  expect_pose_near(p, {0.5, 3, M_PI}, 1e-12);
  // The heading stays wrapped.
  EXPECT_NEAR(compose({0, 0, 3.0}, {0, 0, 3.0}).yaw, 6.0 - 2 * M_PI, 1e-12);
}

TEST(Pose2D, InverseAndBetweenUndoCompose) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-5, 5), ang(-4, 4);
  for (int i = 0; i < 200; ++i) {
    const Pose2D a{pos(rng), pos(rng), ang(rng)}, b{pos(rng), pos(rng), ang(rng)};
    expect_pose_near(compose(a, inverse(a)), {}, 1e-12);
    expect_pose_near(compose(inverse(a), a), {}, 1e-12);
    expect_pose_near(inverse(inverse(a)), a, 1e-12);
    expect_pose_near(compose(a, between(a, b)), b, 1e-12);
    expect_pose_near(between(a, compose(a, b)), b, 1e-12);
  }
  expect_pose_near(inverse({1, 0, M_PI / 2}), {0, 1, -M_PI / 2}, 1e-12);
}

TEST(Pose2D, IsFiniteRefusesNaNAndInfinityInAnyField) {
  EXPECT_TRUE(is_finite(Pose2D{1, 2, 3}));
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  EXPECT_FALSE(is_finite(Pose2D{nan, 0, 0}));
  EXPECT_FALSE(is_finite(Pose2D{0, inf, 0}));
  EXPECT_FALSE(is_finite(Pose2D{0, 0, nan}));
  EXPECT_TRUE(is_finite(Twist2D{1, 2, 3}));
  EXPECT_FALSE(is_finite(Twist2D{nan, 0, 0}));
  EXPECT_FALSE(is_finite(Twist2D{0, -inf, 0}));
  EXPECT_FALSE(is_finite(Twist2D{0, 0, nan}));
}

TEST(Integrate, DrivesStraightAndSidewaysInThePosesFrame) {
  expect_pose_near(integrate({1, 1, M_PI / 2}, {0.5, 0, 0}, 2), {1, 2, M_PI / 2}, 1e-12);
  expect_pose_near(integrate({1, 1, M_PI / 2}, {0, 0.5, 0}, 2), {0, 1, M_PI / 2}, 1e-12);
  expect_pose_near(integrate({1, 1, 0.3}, {0, 0, 0.5}, 2), {1, 1, 1.3}, 1e-12);  // on the spot
}

TEST(Integrate, FollowsTheArcExactlyWhateverTheStep) {
  const Twist2D t{0.5, 0.0, 0.5};  // a circle of radius 1 m
  Pose2D p;
  for (int i = 0; i < 1000; ++i) p = integrate(p, t, 2 * M_PI / 0.5 / 1000);
  expect_pose_near(p, {}, 1e-9);  // a full circle ends where it started
  expect_pose_near(integrate({}, t, M_PI / 2 / 0.5), {1, 1, M_PI / 2}, 1e-12);  // one step
  // Strafing while turning: the body's y axis sweeps the circle instead.
  expect_pose_near(integrate({}, {0, 0.5, 0.5}, M_PI / 2 / 0.5), {-1, 1, M_PI / 2}, 1e-12);
}

TEST(Integrate, KeepsItsPrecisionWhereTheSeriesTakesOver) {
  // Inside |ω·dt| < 1e-6, against the closed form in long double with 1 − cos φ = 2 sin²(φ/2),
  // which does not cancel: in double, 1 − cos φ there would lose some ten digits.
  for (double w : {0.999e-6, 1e-7, -5e-7, 1e-12}) {
    const Pose2D start{0.2, 0.1, 1.0};
    const Twist2D t{0.7, -0.3, w};
    const long double phi = static_cast<long double>(w);
    const long double sx = std::sin(phi) / w, cx = 2 * std::pow(std::sin(phi / 2), 2) / w;
    const long double bx = sx * t.vx - cx * t.vy, by = cx * t.vx + sx * t.vy;
    const long double c = std::cos(1.0L), s = std::sin(1.0L);
    const Pose2D p = integrate(start, t, 1.0);
    EXPECT_NEAR(p.x, static_cast<double>(0.2L + c * bx - s * by), 1e-14) << w;
    EXPECT_NEAR(p.y, static_cast<double>(0.1L + s * bx + c * by), 1e-14) << w;
    EXPECT_NEAR(p.yaw, static_cast<double>(1.0L + phi), 1e-15) << w;
  }
  expect_pose_near(integrate({}, {1, 0, 0}, 1.0), {1, 0, 0}, 0);
}

TEST(Integrate, ABackwardStepUndoesAForwardOne) {
  const Pose2D start{0.3, -1.2, 2.9};
  const Twist2D t{0.4, 0.2, -1.1};
  expect_pose_near(integrate(integrate(start, t, 0.7), t, -0.7), start, 1e-12);
  expect_pose_near(integrate(start, t, 0), start, 0);
}

}  // namespace
}  // namespace mavi
