#pragma once
// Quaternions are Eigen's (Eigen::Quaterniond: Hamilton product, q·v·q⁻¹ rotates a vector from the
// body frame into the reference frame, stored x y z w but constructed (w, x, y, z)); this header
// adds what a planar robot keeps asking of them: the heading, and the rotation of a heading.
//
// Beware that a default-constructed Eigen::Quaterniond is uninitialized, not the identity: write
// Eigen::Quaterniond::Identity().
#include <Eigen/Geometry>

namespace mavi {

// The yaw of q in the Z-Y-X (yaw, pitch, roll) decomposition R = Rz(yaw)·Ry(pitch)·Rx(roll):
// the heading of the body's x axis projected onto the reference xy plane, in (−π, π]. From
// R₁₀ = 2(wz + xy) and R₀₀ = w² + x² − y² − z², written so that the ratio does not depend on |q|
// (the textbook 1 − 2(y² + z²) for R₀₀ holds for unit quaternions only). At pitch ±90° the
// heading is undefined and atan2 returns whatever the rounding leaves.
double yaw_from_quaternion(const Eigen::Quaterniond& q);

// The rotation by yaw about z: (cos(yaw/2), 0, 0, sin(yaw/2)).
Eigen::Quaterniond quaternion_from_yaw(double yaw);

}  // namespace mavi
