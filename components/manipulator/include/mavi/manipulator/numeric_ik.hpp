#pragma once
// A numeric IK for the same chain, for comparison with the analytic one (the benchmark): damped
// least squares (Levenberg–Marquardt style; Nakamura & Hanafusa 1986, Wampler 1986) on the pose
// coordinates (X, Y, Z, θ, φ, ψ):  Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e,  e the pose error (angles wrapped),
// J = ∂pose/∂q, repeated until every component of e is below `tolerance`.
#include "mavi/manipulator/arm_kinematics.hpp"

namespace mavi::manipulator {

struct NumericIkResult {
  JointVector joints{};
  int iterations = 0;
  bool converged = false;
};

NumericIkResult numeric_ik(const ArmGeometry& g, const ArmPose& target, const JointVector& start,
                           double tolerance = 1e-9, int max_iterations = 200,
                           double damping = 1e-3);

}  // namespace mavi::manipulator
