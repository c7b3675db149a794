#pragma once
// Statics of the arm: from motor currents to the force at the tool, and back (pure maths).
//
// Generalized forces, one per joint (N for the lift, N·m for the rotary joints), positive in the
// joint's positive direction. The links' own inertia is neglected (the moves are slow), so they
// balance: τ_motor + τ_gravity + τ_contact = 0.
// Motor: a rotary joint gives τ = k_t (I − b ω − j ω̇), with the gear train's friction b ω and the
//   rotor's inertia j ω̇ (in amperes, at the output) taken out; the lift's lead screw turns the
//   torque into a force, F = 2π η τ / lead, with ω = 2π v / lead — so its rotor spins fast, and the
//   inertia term matters there: 0.01 m/s² is 7.9 rad/s² at the screw, 32 mA, 15 N.
// Gravity (potential V): the lift carries everything, V = m g d0, so τ_g,lift = −m g; the wrist's
//   mass sits at c along the last link, V = m_w g c sin θ4, so τ_g,pitch = −m_w g c cos θ4; the
//   other joints turn about vertical axes (θ1–θ3) or about the last link (θ5): no gravity load.
// Contact: a wrench W = (f, m) at the tool point does virtual work through the geometric Jacobian,
//   τ_contact = Jᵀ W; so the estimate is W = J^{-T} τ_contact, solved with damped least squares
//   (W = (J Jᵀ + λ² I)⁻¹ J τ) so that it stays finite next to a singularity.
#include <array>

#include "mavi/manipulator/arm_description.hpp"

namespace mavi::manipulator {

inline constexpr double kGravity = 9.80665;

struct Wrench {
  std::array<double, 3> force{};   // N, on the tool point from its surroundings, in the arm frame
  std::array<double, 3> torque{};  // N·m
  double force_norm() const;
};

// τ_gravity at q.
JointVector gravity_forces(const ArmStatics& s, const JointVector& q);
// Amperes per unit of generalized force of joint j (A/N for the lift, A/(N·m) otherwise).
double amps_per_unit_force(const ArmStatics& s, std::size_t j);
// τ_motor from the joints' currents (A, signed as the joint), velocities (m/s, rad/s) and
// accelerations (m/s², rad/s²).
JointVector motor_forces(const ArmStatics& s, const JointVector& currents,
                         const JointVector& velocities, const JointVector& accelerations);
// τ_contact = −τ_motor − τ_gravity.
JointVector contact_forces(const ArmStatics& s, const JointVector& q, const JointVector& currents,
                           const JointVector& velocities, const JointVector& accelerations);
// The motor's rad/s (or rad/s²) for joint j's m/s or rad/s: the lift's screw turns 2π per lead.
double motor_rate(const ArmStatics& s, std::size_t j, double joint_rate);
// W from τ_contact at q.
Wrench tool_wrench(const ArmGeometry& g, const JointVector& q, const JointVector& contact);
// Jᵀ W: what a wrench at the tool does to each joint (the simulator's side of the same physics).
JointVector joint_forces(const ArmGeometry& g, const JointVector& q, const Wrench& w);

}  // namespace mavi::manipulator
