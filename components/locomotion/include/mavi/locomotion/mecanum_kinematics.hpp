#pragma once
// Kinematics of MAVI's four Mecanum wheels (pure maths, no middleware).
//
// Convention. base_link: x forward, y left, z up (REP 103). Wheel i sits at (x_i, y_i): front-left
// (lx, ly), front-right (lx, −ly), rear-left (−lx, ly), rear-right (−lx, −ly). A wheel speed ω_i
// (rad/s) is positive when the wheel rolls the robot forward; how each motor is mounted (its sign)
// belongs to the DCM's bus layout, not here. The rollers are at 45°: at the ground contact the
// roller axis is a_i = (cos 45°, s_i sin 45°) with s = −1 for front-left and rear-right, s = +1 for
// front-right and rear-left (seen from above, the contact rollers form an X).
//
// Derivation. The wheel hub moves with the body: v_i = (v_x − ω y_i, v_y + ω x_i). The wheel drives
// its contact point forward at r·ω_i; the roller there rolls freely across its axis and cannot
// slide along it, so the velocity left to the roller has no component along a_i:
//     (v_i − r ω_i x̂) · a_i = 0
//     ⇒ r ω_i cos 45° = (v_x − ω y_i) cos 45° + s_i (v_y + ω x_i) sin 45°
//     ⇒ r ω_i = v_x + s_i v_y + (s_i x_i − y_i) ω.
// With k = lx + ly this gives the inverse kinematics
//     ω_FL = (v_x − v_y − k ω) / r        ω_FR = (v_x + v_y + k ω) / r
//     ω_RL = (v_x + v_y − k ω) / r        ω_RR = (v_x − v_y + k ω) / r.
// (The paper's version has the signs of v_y and ω mixed up between the wheels and the k ω term
// outside the parenthesis; the round-trip tests below catch any such slip.)
// Forward kinematics: four equations for three unknowns, A t = r ω; the wheels of a rigid base
// agree only if ω_FL + ω_FR = ω_RL + ω_RR (the left null space of A is (1, 1, −1, −1)). The
// least-squares twist, t = (AᵀA)⁻¹ Aᵀ r ω, with
// AᵀA = diag(4, 4, 4k²), is
//     v_x = r (ω_FL + ω_FR + ω_RL + ω_RR) / 4
//     v_y = r (−ω_FL + ω_FR + ω_RL − ω_RR) / 4
//     ω   = r (−ω_FL + ω_FR − ω_RL + ω_RR) / (4k)
// and IK∘FK and FK∘IK are the identity on consistent wheel speeds.
#include <array>

#include "mavi/geometry/pose2d.hpp"  // mavi::Twist2D: m/s, m/s, rad/s in base_link

namespace mavi::locomotion {

// Front-left, front-right, rear-left, rear-right; rad/s, positive rolls the robot forward.
using WheelSpeeds = std::array<double, 4>;

struct MecanumGeometry {
  double wheel_radius = 0.076;
  double lx = 0.225;  // half the wheelbase
  double ly = 0.215;  // half the track
};

WheelSpeeds inverse_kinematics(const MecanumGeometry& g, const Twist2D& t);
Twist2D forward_kinematics(const MecanumGeometry& g, const WheelSpeeds& w);

// A wheel whose reading was lost, from the other three: its speed is the one that keeps the four
// consistent, ω_FL + ω_FR = ω_RL + ω_RR (the left null space above). Three wheels fix the twist
// (A without one row is still of rank 3), and the four-wheel forward kinematics of the completed
// speeds is that twist. `missing` is the index (0 front-left … 3 rear-right).
WheelSpeeds complete_from_three(const WheelSpeeds& w, int missing);

// When a wheel would exceed `max_wheel_speed`, all four are scaled by the same factor, so the
// direction of motion (and the ratio of translation to rotation) is kept. Returns the factor (≤ 1).
double saturate(WheelSpeeds& w, double max_wheel_speed);

}  // namespace mavi::locomotion
