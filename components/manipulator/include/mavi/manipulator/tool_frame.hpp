#pragma once
// The tool's pose between base_link (where users and ROS tools give it, as a position and a
// quaternion) and the arm's own (X, Y, Z, pitch θ, yaw φ, roll ψ); and a twist of the tool as rates
// of those (pure maths).
//
// Orientation: R = Rz(φ) · Ry(−θ) · Rx(ψ) — the tool's x axis is its pointing direction
// t = (cos θ cos φ, cos θ sin φ, sin θ), tilted up by θ; ψ turns it about t. Inverse, from R:
// θ = asin(R₂₀), φ = atan2(R₁₀, R₀₀), ψ = atan2(R₂₁, R₂₂).
// The arm is mounted with a yaw only (the lift stands vertical): p_arm = Rz(−yaw)(p_base − t).
// Angular velocity: ω = φ̇ z + θ̇ a + ψ̇ t with the pitch axis a = (sin φ, −cos φ, 0), which is
// orthogonal to z and t, so θ̇ = ω·a; the horizontal part gives ψ̇ cos θ = ω_x cos φ + ω_y sin φ;
// then φ̇ = ω_z − ψ̇ sin θ. Singular at θ = ±90° (t along z: yaw and roll are the same turn).
#include <Eigen/Geometry>
#include <array>
#include <optional>

#include "mavi/manipulator/arm_description.hpp"

namespace mavi::manipulator {

using Vec3 = std::array<double, 3>;

// nullopt for a non-finite input or a quaternion far from unit length (|q| outside [0.9, 1.1]: a
// typo, not rounding); a near-unit one is normalized.
std::optional<ArmPose> arm_pose_from_base(const ArmMount& mount, const Vec3& position,
                                          const Eigen::Quaterniond& orientation);
void base_from_arm_pose(const ArmMount& mount, const ArmPose& pose, Vec3& position,
                        Eigen::Quaterniond& orientation);
// A vector (a velocity, a force) from base_link into the arm frame, and back.
Vec3 to_arm_frame(const ArmMount& mount, const Vec3& v);
Vec3 to_base_frame(const ArmMount& mount, const Vec3& v);

struct AngleRates {
  double pitch = 0, yaw = 0, roll = 0;
};
// nullopt within 1e-6 of cos θ = 0.
std::optional<AngleRates> angle_rates(const ArmPose& pose, const Vec3& omega);

}  // namespace mavi::manipulator
