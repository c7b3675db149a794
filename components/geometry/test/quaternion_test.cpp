#include "mavi/geometry/quaternion.hpp"

#include <gtest/gtest.h>

#include <random>

#include "mavi/geometry/pose2d.hpp"

namespace mavi {
namespace {

TEST(Quaternion, YawRoundTripsThroughTheRotationAboutZ) {
  for (double yaw = -M_PI + 0.01; yaw <= M_PI; yaw += 0.05)
    EXPECT_NEAR(yaw_from_quaternion(quaternion_from_yaw(yaw)), yaw, 1e-12) << yaw;
  EXPECT_NEAR(yaw_from_quaternion(quaternion_from_yaw(M_PI)), M_PI, 1e-12);
  EXPECT_NEAR(yaw_from_quaternion(quaternion_from_yaw(-M_PI)), M_PI, 1e-12);  // wrapped
  EXPECT_NEAR(yaw_from_quaternion(quaternion_from_yaw(5.0)), 5.0 - 2 * M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(yaw_from_quaternion(Eigen::Quaterniond::Identity()), 0.0);
}

TEST(Quaternion, FromYawIsEigensAngleAxisAboutZ) {
  const Eigen::Quaterniond q = quaternion_from_yaw(0.7);
  const Eigen::Quaterniond e(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(q.angularDistance(e), 0.0, 1e-12);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x.x(), std::cos(0.7), 1e-15);
  EXPECT_NEAR(x.y(), std::sin(0.7), 1e-15);
}

TEST(Quaternion, YawIsTheZyxYawWhateverThePitchAndRoll) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), tilt(-1.4, 1.4);
  for (int i = 0; i < 500; ++i) {
    const double y = yaw(rng), p = tilt(rng), r = tilt(rng);
    const Eigen::Quaterniond q = Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX());
    EXPECT_NEAR(wrap_angle(yaw_from_quaternion(q) - y), 0.0, 1e-9) << y << " " << p << " " << r;
    // The heading of the body's x axis seen from above.
    const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(wrap_angle(yaw_from_quaternion(q) - std::atan2(x.y(), x.x())), 0.0, 1e-9);
    // Of −q (the same rotation) too.
    EXPECT_NEAR(wrap_angle(yaw_from_quaternion(Eigen::Quaterniond(-q.coeffs())) - y), 0.0, 1e-9);
  }
}

TEST(Quaternion, YawDoesNotDependOnTheLengthOfTheQuaternion) {
  const Eigen::Quaterniond q =
      quaternion_from_yaw(2.5) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  for (double scale : {0.5, 0.9, 1.0, 1.1, 3.0})
    EXPECT_NEAR(yaw_from_quaternion(Eigen::Quaterniond(scale * q.coeffs())), 2.5, 1e-12) << scale;
}

}  // namespace
}  // namespace mavi
