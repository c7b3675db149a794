#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mavi/manipulator/arm_statics.hpp"
#include "mavi/robot/robot_description.hpp"

namespace mavi::manipulator {
namespace {

const ArmDescription kArm = load_arm_description(
    std::string(MAVI_SOURCE_DIR) + "/params/arm.yaml",
    robot::RobotDescription::load(std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf"));

// Joints away from the singularities (a stretched or folded elbow, the tool straight up or down).
JointVector random_joints(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q;
  for (std::size_t j = 0; j < 6; ++j)
    q[j] = kArm.limits.lower[j] + u(rng) * (kArm.limits.upper[j] - kArm.limits.lower[j]);
  q[2] = (u(rng) < 0.5 ? -1 : 1) * (0.6 + 1.6 * u(rng));
  q[4] = -1.0 + 2.0 * u(rng);
  return q;
}

TEST(ArmStatics, AWrenchAtTheToolIsRecoveredFromTheJointForcesItCauses) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 10.0);
  for (int i = 0; i < 2000; ++i) {
    const JointVector q = random_joints(rng);
    Wrench w;
    for (auto& f : w.force) f = n(rng);
    for (auto& t : w.torque) t = 0.1 * n(rng);
    const Wrench back = tool_wrench(kArm.geometry, q, joint_forces(kArm.geometry, q, w));
    double err = 0, size = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      err += std::pow(back.force[k] - w.force[k], 2);
      size += std::pow(w.force[k], 2);
    }
    ASSERT_LT(std::sqrt(err), 0.05 * std::sqrt(size) + 0.05)
        << "at " << i;  // the damping's bias, a few %
  }
}

TEST(ArmStatics, HoldingAgainstGravityAloneIsNoContact) {
  const JointVector q{0.3, 0.4, 1.2, -0.5, 0.4, 0.2};
  const JointVector g = gravity_forces(kArm.statics, q);
  EXPECT_NEAR(g[0], -3.0 * kGravity, 1e-12);
  EXPECT_NEAR(g[4], -0.6 * kGravity * 0.09 * std::cos(0.4), 1e-12);
  JointVector currents{};
  for (std::size_t j = 0; j < 6; ++j) currents[j] = -g[j] * amps_per_unit_force(kArm.statics, j);
  EXPECT_GT(currents[0], 0) << "the lift's motor pushes up";
  const JointVector c = contact_forces(kArm.statics, q, currents, {}, {});
  for (double v : c) EXPECT_NEAR(v, 0.0, 1e-9);
  EXPECT_LT(tool_wrench(kArm.geometry, q, c).force_norm(), 1e-9);
}

TEST(ArmStatics, FrictionAndRotorInertiaAreTakenOutOfTheLiftCurrent) {
  // The lift moving up at 7 mm/s and accelerating at 0.01 m/s²: its motor draws for friction and
  // rotor inertia on top of the weight; none of it is contact.
  const JointVector q{0.3, 0.4, 1.2, -0.5, 0.0, 0.0};
  const double rate = 2 * M_PI / 0.008;
  JointVector currents{};
  currents[0] = 3.0 * kGravity * amps_per_unit_force(kArm.statics, 0) + 0.05 * 0.007 * rate +
                0.004 * 0.01 * rate;
  currents[4] = 0.6 * kGravity * 0.09 / 1.5;
  const JointVector c =
      contact_forces(kArm.statics, q, currents, {0.007, 0, 0, 0, 0, 0}, {0.01, 0, 0, 0, 0, 0});
  for (double v : c) EXPECT_NEAR(v, 0.0, 1e-9);
}

}  // namespace
}  // namespace mavi::manipulator
