#include "mavi/ptru/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mavi::ptru {
namespace {

TEST(Rotation, CanonicalIsUnitWithANonNegativeW) {
  const Eigen::Quaterniond c = canonical({-2, 0.4, -1, 0.2});
  EXPECT_NEAR(c.norm(), 1.0, 1e-15);
  EXPECT_GT(c.w(), 0.0);
  EXPECT_NEAR(c.angularDistance(Eigen::Quaterniond(-2, 0.4, -1, 0.2).normalized()), 0.0, 1e-12);
  const Eigen::Quaterniond already = canonical({0.5, 0.5, 0.5, 0.5});
  EXPECT_EQ(already.coeffs(), Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5).coeffs());
}

TEST(Rotation, ExpAndLogAreInverseUpToAHalfTurn) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 500; ++i) {
    Vec3 r{u(rng), u(rng), u(rng)};
    const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double angle = 3.1 * std::abs(u(rng));  // in [0, π): log's range
    for (double& c : r) c *= angle / n;
    const Vec3 back = log_map(exp_map(r));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], r[k], 1e-12) << i;
    EXPECT_NEAR(exp_map(r).norm(), 1.0, 1e-15);
  }
  // Tiny rotations take the first-order branch and still round-trip.
  const Vec3 tiny{1e-14, -2e-14, 3e-14};
  const Vec3 back = log_map(exp_map(tiny));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], tiny[k], 1e-20);
  // log(−q) = log(q): the same rotation.
  const Eigen::Quaterniond q = exp_map({0.3, -0.2, 0.9});
  const Vec3 a = log_map(q), b = log_map(Eigen::Quaterniond(-q.coeffs()));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-15);
}

TEST(Rotation, ExpIsAConstantAngularVelocity) {
  // exp(ω t) turns about ω by |ω| t: Eigen's AngleAxis agrees.
  const Vec3 w{0.0, 0.6, 0.8};  // unit axis
  const Eigen::Quaterniond q = exp_map({w[0] * 0.7, w[1] * 0.7, w[2] * 0.7});
  const Eigen::Quaterniond e(Eigen::AngleAxisd(0.7, Eigen::Vector3d(w[0], w[1], w[2])));
  EXPECT_NEAR(q.angularDistance(e), 0.0, 1e-12);
}

TEST(Rotation, AboutAxesRotateTheBasisAsTheRightHandSays) {
  const Vec3 y = rotate(about_z(M_PI / 2), {1, 0, 0});  // x → y
  EXPECT_NEAR(y[0], 0.0, 1e-15);
  EXPECT_NEAR(y[1], 1.0, 1e-15);
  const Vec3 z = rotate(about_x(M_PI / 2), {0, 1, 0});  // y → z
  EXPECT_NEAR(z[1], 0.0, 1e-15);
  EXPECT_NEAR(z[2], 1.0, 1e-15);
  const Vec3 x = rotate(about_y(M_PI / 2), {0, 0, 1});  // z → x
  EXPECT_NEAR(x[0], 1.0, 1e-15);
  EXPECT_NEAR(x[2], 0.0, 1e-15);
}

TEST(Rotation, ViewAngleIgnoresRollAroundTheLineOfSight) {
  const Eigen::Quaterniond a = about_z(0.4) * about_y(-0.2);
  EXPECT_NEAR(view_angle(a, a * about_x(1.2)), 0.0, 1e-12);  // rolled: same line of sight
  EXPECT_NEAR(a.angularDistance(a * about_x(1.2)), 1.2, 1e-12);
  EXPECT_NEAR(view_angle(a, a * about_z(0.3)), 0.3, 1e-12);
  EXPECT_NEAR(view_angle(Eigen::Quaterniond::Identity(), about_z(M_PI)), M_PI, 1e-12);
}

}  // namespace
}  // namespace mavi::ptru
