#include "mavi/manipulator/numeric_ik.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace mavi::manipulator {

NumericIkResult numeric_ik(const ArmGeometry& g, const ArmPose& target, const JointVector& start,
                           double tolerance, int max_iterations, double damping) {
  NumericIkResult r;
  Eigen::Matrix<double, 6, 1> q;
  for (int j = 0; j < 6; ++j) q[j] = start[static_cast<std::size_t>(j)];
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    JointVector qa;
    for (int j = 0; j < 6; ++j) qa[static_cast<std::size_t>(j)] = q[j];
    const ArmPose p = forward_kinematics(g, qa);
    Eigen::Matrix<double, 6, 1> e;
    e << target.x - p.x, target.y - p.y, target.z - p.z, wrap_angle(target.pitch - p.pitch),
        wrap_angle(target.yaw - p.yaw), wrap_angle(target.roll - p.roll);
    if (e.cwiseAbs().maxCoeff() < tolerance) {
      r.converged = true;
      break;
    }
    // ∂pose/∂q: the position rows of the geometric Jacobian; the angles are joint sums.
    const Jacobian G = geometric_jacobian(g, qa);
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    for (int row = 0; row < 3; ++row) {
      for (int j = 0; j < 6; ++j)
        J(row, j) = G[static_cast<std::size_t>(row)][static_cast<std::size_t>(j)];
    }
    J(3, 4) = 1;                      // pitch = θ4
    J(4, 1) = J(4, 2) = J(4, 3) = 1;  // yaw = θ1 + θ2 + θ3
    J(5, 5) = 1;                      // roll = θ5
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + damping * damping * Eigen::Matrix<double, 6, 6>::Identity();
    q += J.transpose() * A.ldlt().solve(e);
  }
  for (int j = 0; j < 6; ++j) r.joints[static_cast<std::size_t>(j)] = q[j];
  return r;
}

}  // namespace mavi::manipulator
