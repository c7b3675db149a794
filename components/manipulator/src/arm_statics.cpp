#include "mavi/manipulator/arm_statics.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace mavi::manipulator {

double Wrench::force_norm() const {
  return std::sqrt(force[0] * force[0] + force[1] * force[1] + force[2] * force[2]);
}

JointVector gravity_forces(const ArmStatics& s, const JointVector& q) {
  JointVector t{};
  t[0] = -s.lifted_mass_kg * kGravity;
  t[4] = -s.wrist_mass_kg * kGravity * s.wrist_com_m * std::cos(q[4]);
  return t;
}

double amps_per_unit_force(const ArmStatics& s, std::size_t j) {
  const double per_torque = 1.0 / s.torque_constant_nm_per_a;
  // F = 2π η τ / lead  ⇒  τ per N = lead / (2π η).
  return j == 0 ? per_torque * s.lift_lead_m_per_rev / (2 * M_PI * s.lift_efficiency) : per_torque;
}

double motor_rate(const ArmStatics& s, std::size_t j, double joint_rate) {
  return j == 0 ? joint_rate * 2 * M_PI / s.lift_lead_m_per_rev : joint_rate;
}

JointVector motor_forces(const ArmStatics& s, const JointVector& currents,
                         const JointVector& velocities, const JointVector& accelerations) {
  JointVector t{};
  for (std::size_t j = 0; j < 6; ++j) {
    const double drive = currents[j] -
                         s.motor_viscous_a_per_rad_s * motor_rate(s, j, velocities[j]) -
                         s.motor_inertia_a_per_rad_s2 * motor_rate(s, j, accelerations[j]);
    t[j] = drive / amps_per_unit_force(s, j);
  }
  return t;
}

JointVector contact_forces(const ArmStatics& s, const JointVector& q, const JointVector& currents,
                           const JointVector& velocities, const JointVector& accelerations) {
  const JointVector m = motor_forces(s, currents, velocities, accelerations),
                    g = gravity_forces(s, q);
  JointVector c{};
  for (std::size_t j = 0; j < 6; ++j) c[j] = -m[j] - g[j];
  return c;
}

namespace {
Eigen::Matrix<double, 6, 6> jacobian_matrix(const ArmGeometry& g, const JointVector& q) {
  const Jacobian J = geometric_jacobian(g, q);
  Eigen::Matrix<double, 6, 6> m;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c)
      m(r, c) = J[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  }
  return m;
}
}  // namespace

Wrench tool_wrench(const ArmGeometry& g, const JointVector& q, const JointVector& contact) {
  const Eigen::Matrix<double, 6, 6> J = jacobian_matrix(g, q);
  Eigen::Matrix<double, 6, 1> tau;
  for (int j = 0; j < 6; ++j) tau(j) = contact[static_cast<std::size_t>(j)];
  constexpr double kDamping =
      0.01;  // λ: 1 % beside the smallest J Jᵀ entries here (0.01–1) away from singularities, and a
             // cap of 1/(2λ) on the gain next to one
  const Eigen::Matrix<double, 6, 6> A =
      J * J.transpose() + kDamping * kDamping * Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::Matrix<double, 6, 1> w = A.ldlt().solve(J * tau);
  Wrench out;
  for (int i = 0; i < 3; ++i) {
    out.force[static_cast<std::size_t>(i)] = w(i);
    out.torque[static_cast<std::size_t>(i)] = w(i + 3);
  }
  return out;
}

JointVector joint_forces(const ArmGeometry& g, const JointVector& q, const Wrench& w) {
  const Jacobian J = geometric_jacobian(g, q);
  JointVector t{};
  for (std::size_t j = 0; j < 6; ++j) {
    for (std::size_t r = 0; r < 3; ++r) t[j] += J[r][j] * w.force[r] + J[r + 3][j] * w.torque[r];
  }
  return t;
}

}  // namespace mavi::manipulator
