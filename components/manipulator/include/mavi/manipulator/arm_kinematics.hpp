#pragma once
// Kinematics of MAVI's cylindrical arm (pure maths, no middleware).
//
// The chain, in the arm frame (z up; its origin below the lift, on the first joint's axis):
//   d0   the lift, prismatic along z: the planar arm rides at height l0 + d0;
//   θ1   about z at the origin, link l1;   θ2 about z at the elbow, link l2;
//   θ3   about z at the wrist-yaw joint, link l3;   the arm's heading is φ = θ1 + θ2 + θ3;
//   θ4   the wrist's pitch, about the horizontal axis across the heading (positive lifts the
//        tool), links l4 + l5 to the tool point;   θ5 the roll about that last link.
// Forward kinematics, with e(a) = (cos a, sin a) and L = l4 + l5:
//   (X, Y) = l1 e(θ1) + l2 e(θ1 + θ2) + (l3 + L cos θ4) e(φ),   Z = l0 + d0 + L sin θ4,
//   pitch θ = θ4, yaw φ = θ1 + θ2 + θ3, roll ψ = θ5.
// Inverse kinematics, analytic (the paper's, corrected):
//   θ4 = θ, θ5 = ψ, d0 = Z − l0 − L sin θ;
//   the wrist-yaw joint at w = (X, Y) − (l3 + L cos θ) e(φ), at distance ρ = |w| from the origin;
//   the two-link triangle (l1, l2, ρ): by the law of cosines at the elbow,
//     cos θ2 = (ρ² − l1² − l2²) / (2 l1 l2),  θ2 = ±acos(·)  (the two elbow branches);
//   and at the origin, the angle β between w and link l1,
//     cos β = (ρ² + l1² − l2²) / (2 l1 ρ)   — ρ² + l1² − l2², not the paper's argument —,
//     θ1 = atan2(w_y, w_x) − β for θ2 ≥ 0, + β for θ2 < 0;
//   θ3 = φ − θ1 − θ2 (the paper writes ψ here: the roll has nothing to do with it), wrapped to (−π,
//   π].
// Failures are typed, never NaN: a non-finite target; ρ outside [|l1 − l2|, l1 + l2] or d0 outside
// the lift (out of reach); ρ ≈ 0, the wrist over the first axis, where θ1 is undetermined
// (singular); a joint beyond its limit.
#include <array>
#include <optional>
#include <string>

namespace mavi::manipulator {

struct ArmGeometry {
  double l0 = 0.45;  // height of the arm's plane above the arm frame with the lift at 0
  double l1 = 0.30, l2 = 0.25, l3 = 0.10, l4 = 0.10, l5 = 0.12;
};

// d0, θ1, θ2, θ3, θ4, θ5 (m, then rad).
using JointVector = std::array<double, 6>;

struct JointLimits {
  JointVector lower{0.0, -2.5, -2.6, -2.6, -1.6, -3.1};
  JointVector upper{0.6, 2.5, 2.6, 2.6, 1.6, 3.1};
};

struct ArmPose {
  double x = 0, y = 0, z = 0;           // the tool point, m, in the arm frame
  double pitch = 0, yaw = 0, roll = 0;  // θ, φ, ψ
};

enum class Branch { kElbowPositive, kElbowNegative };  // the sign of θ2

enum class IkError { kNotFinite, kOutOfReach, kSingular, kJointLimit };
const char* to_string(IkError e);

struct IkResult {
  std::optional<JointVector> joints;
  IkError error = IkError::kNotFinite;  // when no joints
  std::string detail;                   // which joint or distance, in words
  bool ok() const { return joints.has_value(); }
};

ArmPose forward_kinematics(const ArmGeometry& g, const JointVector& q);

// One branch.
IkResult inverse_kinematics(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p,
                            Branch branch);
// Both branches tried; the solution nearest `current` (joint-space distance) wins.
IkResult inverse_kinematics(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p,
                            const JointVector& current);

bool reachable(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p);
// For teleoperation that pushes past the workspace: the pose with the wrist's distance clamped
// into the reachable ring and the height into the lift's travel, the orientation kept.
ArmPose nearest_reachable(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p);

// The geometric Jacobian at q: rows vx, vy, vz, ωx, ωy, ωz of the tool point; one column per joint.
using Jacobian = std::array<std::array<double, 6>, 6>;  // [row][joint]
Jacobian geometric_jacobian(const ArmGeometry& g, const JointVector& q);

double wrap_angle(double a);  // to (−π, π]

}  // namespace mavi::manipulator
