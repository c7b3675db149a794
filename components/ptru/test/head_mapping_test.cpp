#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mavi/ptru/head_mapping.hpp"

namespace mavi::ptru {
namespace {

// R from the angles by matrices, independently of the quaternion code: Rz(pan) Ry(tilt) Rx(roll).
std::array<double, 9> matrix(const PtruAngles& a) {
  const double cz = std::cos(a.pan), sz = std::sin(a.pan), cy = std::cos(a.tilt),
               sy = std::sin(a.tilt);
  const double cx = std::cos(a.roll), sx = std::sin(a.roll);
  return {cz * cy,
          cz * sy * sx - sz * cx,
          cz * sy * cx + sz * sx,
          sz * cy,
          sz * sy * sx + cz * cx,
          sz * sy * cx - cz * sx,
          -sy,
          cy * sx,
          cy * cx};
}

std::array<double, 9> matrix(const Eigen::Quaterniond& q) {
  std::array<double, 9> m{};
  for (int c = 0; c < 3; ++c) {
    Vec3 e{0, 0, 0};
    e[static_cast<std::size_t>(c)] = 1;
    const Vec3 v = rotate(q, e);
    for (int r = 0; r < 3; ++r)
      m[static_cast<std::size_t>(3 * r + c)] = v[static_cast<std::size_t>(r)];
  }
  return m;
}

TEST(HeadMapping, AnglesToOrientationAndBackIsTheIdentityWithinTheLimits) {
  std::mt19937 rng(2);
  const PtruLimits limits;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100000; ++i) {
    const PtruAngles a{0.9 * limits.upper.pan * u(rng), 0.9 * limits.upper.tilt * u(rng),
                       0.9 * limits.upper.roll * u(rng)};
    const Eigen::Quaterniond q = orientation_of(a);
    // The chain order: the quaternion is the matrices' product Rz · Ry · Rx.
    const auto m1 = matrix(a), m2 = matrix(q);
    for (std::size_t k = 0; k < 9; ++k) ASSERT_NEAR(m1[k], m2[k], 1e-12);
    const PtruAngles b = angles_of(q);
    ASSERT_NEAR(b.pan, a.pan, 1e-9);
    ASSERT_NEAR(b.tilt, a.tilt, 1e-9);
    ASSERT_NEAR(b.roll, a.roll, 1e-9);
    const auto c = command_for(q, limits);
    ASSERT_TRUE(c);
    ASSERT_FALSE(c->saturated);
    ASSERT_LT(c->rotation_error, 1e-9);
  }
}

TEST(HeadMapping, ThePapersFormulaIsTheOtherOrder) {
  // A large pan, tilt and roll: the paper's decomposition (R = Rx(ψ) Ry(φ) Rz(θ)) of the head's
  // orientation gives angles that, stacked as MAVI's chain stacks them, point elsewhere.
  const PtruAngles a{0.8, 0.5, 0.4};
  const Eigen::Quaterniond q = orientation_of(a);
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double theta = std::atan2(-2 * (x * y - w * z), w * w + x * x - y * y - z * z);
  const double phi = std::asin(2 * (x * z + w * y));
  const double psi = std::atan2(-2 * (y * z - w * x), w * w - x * x - y * y + z * z);
  const Eigen::Quaterniond xyz = about_x(psi) * about_y(phi) * about_z(theta);
  EXPECT_LT(q.angularDistance(xyz), 1e-9) << "the paper's formula is exact for its own order";
  EXPECT_GT(q.angularDistance(orientation_of({theta, phi, psi})), 0.05)
      << "but not for a pan-tilt-roll head";
}

TEST(HeadMapping, GimbalLockGivesTheWholeTurnToThePan) {
  PtruLimits open;
  open.lower = {-3.2, -1.6, -3.2};
  open.upper = {3.2, 1.6, 3.2};
  for (const double tilt : {M_PI / 2, -M_PI / 2}) {
    const Eigen::Quaterniond q = orientation_of({0.7, tilt, 0.3});
    const PtruAngles a = angles_of(q);
    EXPECT_EQ(a.roll, 0.0);
    EXPECT_NEAR(std::fabs(a.tilt), M_PI / 2, 1e-6);
    EXPECT_LT(q.angularDistance(orientation_of(a)), 1e-6)
        << "the same orientation, with the free angle in the pan";
  }
}

TEST(HeadMapping, LimitsSaturateSmoothlyAndTheViewErrorIsReported) {
  const PtruLimits limits;
  const auto c = command_for(orientation_of({3.0, 0.0, 0.0}), limits);  // beyond the pan's 2.8
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->saturated);
  EXPECT_LE(c->angles.pan, limits.upper.pan);
  EXPECT_GT(c->angles.pan, 0.9 * limits.upper.pan);
  EXPECT_NEAR(c->view_error, 3.0 - c->angles.pan, 1e-9);
  // Continuous, and with a continuous slope, across the knee.
  const double knee = (1 - limits.knee) * limits.upper.tilt;
  EXPECT_NEAR(saturate(knee + 1e-7, -0.8, 0.8, 0.1) - saturate(knee - 1e-7, -0.8, 0.8, 0.1), 2e-7,
              1e-10);
  double previous = 0;
  for (double a = 0; a < 3; a += 0.01) {
    const double s = saturate(a, -0.8, 0.8, 0.1);
    EXPECT_GE(s, previous);
    EXPECT_LT(s, 0.8 + 1e-12);
    previous = s;
  }
  EXPECT_NEAR(saturate(-5, -0.5, 0.5, 0.1), -0.5, 1e-6);
}

TEST(HeadMapping, NonFiniteOrDegenerateQuaternionsAreRefusedAndOthersNormalized) {
  const PtruLimits limits;
  EXPECT_FALSE(command_for({std::numeric_limits<double>::quiet_NaN(), 0, 0, 0}, limits));
  EXPECT_FALSE(command_for({0, 0, 0, 0}, limits));
  EXPECT_FALSE(command_for({std::numeric_limits<double>::infinity(), 0, 0, 0}, limits));
  const Eigen::Quaterniond q = orientation_of({0.3, 0.2, 0.1});
  const auto c = command_for({1.5 * q.w(), 1.5 * q.x(), 1.5 * q.y(), 1.5 * q.z()}, limits);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->angles.pan, 0.3, 1e-9);
}

TEST(HeadMapping, APanThroughTheBackIsTakenTheShortWay) {
  PtruLimits wide;
  wide.lower.pan = -4.0;
  wide.upper.pan = 4.0;
  const auto c = command_for(orientation_of({-3.1, 0, 0}), wide, {3.1, 0, 0});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->angles.pan, 2 * M_PI - 3.1, 1e-9) << "on from +3.1, not back through 0";
  // With MAVI's ±2.8: a head looking behind, past 180°, keeps the PTRU at the limit on its side
  // rather than swinging it across; once the head is back in range, the PTRU follows it there.
  const PtruLimits mavi;
  const auto behind = command_for(orientation_of({-3.05, 0, 0}), mavi, {2.78, 0, 0});
  ASSERT_TRUE(behind);
  EXPECT_GT(behind->angles.pan, 2.7);
  const auto back = command_for(orientation_of({-2.0, 0, 0}), mavi, {2.78, 0, 0});
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->angles.pan, -2.0, 1e-9);
}

}  // namespace
}  // namespace mavi::ptru
