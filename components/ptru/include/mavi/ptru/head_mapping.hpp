#pragma once
// The HMD's orientation to the PTRU's three joint angles, and back (pure maths).
//
// The chain, as params/mavi.urdf has it: ptru_pan turns about the body's vertical z, ptru_tilt
// about the pan-turned y (positive looks down, as a rotation about +y turns x towards −z),
// ptru_roll about the tilted x, the cameras' line of sight. So the head's orientation is
//   R = Rz(pan) · Ry(tilt) · Rx(roll)        (intrinsic z, y', x'' — "ZYX").
// Inverse, from R's entries: pan = atan2(R₁₀, R₀₀), tilt = asin(−R₂₀), roll = atan2(R₂₁, R₂₂).
// The paper's formula, θc = atan2(−2(qx qy − qw qz), qw² + qx² − qy² − qz²) etc., reads the other
// order, R = Rx(ψ)·Ry(φ)·Rz(θ): an outer roll joint, which MAVI's head does not have; it agrees
// with ZYX only for small angles.
// Gimbal lock (tilt = ±90°, |R₂₀| = 1): pan and roll turn about the same axis; roll is set to 0
// and pan takes the whole turn, pan = atan2(−R₀₁, R₁₁).
// Joint limits saturate smoothly: inside (1 − knee) of a limit a joint follows the request; in
// the last `knee` it approaches the limit as L(1 − k) + kL·tanh((a − L(1 − k))/(kL)), continuous
// with its slope, so the head never slams into a stop at speed. The view error of the saturated
// head (the great-circle angle between the request's line of sight and the head's) is reported.
#include <optional>

#include "mavi/ptru/rotation.hpp"

namespace mavi::ptru {

struct PtruAngles {
  double pan = 0, tilt = 0, roll = 0;  // rad
};

struct PtruLimits {
  PtruAngles lower{-2.8, -0.8, -0.5};
  PtruAngles upper{2.8, 0.8, 0.5};
  double knee = 0.1;  // the share of each limit where the saturation bends
};

Eigen::Quaterniond orientation_of(const PtruAngles& a);
PtruAngles angles_of(const Eigen::Quaterniond& q);  // q normalized first

struct HeadCommand {
  PtruAngles angles;                                             // within the limits
  Eigen::Quaterniond achieved = Eigen::Quaterniond::Identity();  // the head's orientation there
  double view_error = 0;      // rad, between the requested and the achieved line of sight
  double rotation_error = 0;  // rad, the whole rotation between them (roll included)
  bool saturated = false;
};

// nullopt for a non-finite quaternion or one far from unit length (|q| outside [0.5, 2]).
// `current`: the pan is taken the short way round from it (pan ± 2π where the limits allow), so a
// head turning through 180° does not send the PTRU back the long way; a pan beyond the limits
// holds at the limit on the side the head is on.
std::optional<HeadCommand> command_for(const Eigen::Quaterniond& requested,
                                       const PtruLimits& limits, const PtruAngles& current = {});

// The smooth saturation of one angle into [lower, upper].
double saturate(double a, double lower, double upper, double knee);

}  // namespace mavi::ptru
