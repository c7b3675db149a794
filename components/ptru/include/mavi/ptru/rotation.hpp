#pragma once
// Quaternions and rotation vectors for head orientations (pure maths, header-light).
//
// Quaternions are Eigen's (Eigen::Quaterniond: Hamilton product, constructed (w, x, y, z)); its
// own product, conjugate(), norm(), slerp() (the short way) and angularDistance() (the angle of
// the rotation between two, in [0, π]) are used as they are. What is here is what Eigen lacks.
// Conventions: q·v·q⁻¹ rotates a vector from the head frame into the reference frame; frames as
// in ROS: x forward (the line of sight), y left, z up.
// The exponential map takes a rotation vector r (axis × angle) to a quaternion,
// exp(r) = (cos(|r|/2), sin(|r|/2) r/|r|), and log is its inverse with the angle in [0, π], so
// q₁ = exp(ω t) · q₀ turns q₀ at the constant angular velocity ω (in the reference frame) for t.
#include <Eigen/Geometry>
#include <array>

namespace mavi::ptru {

using Vec3 = std::array<double, 3>;

// Normalized, with w ≥ 0 (q and −q are the same rotation): one representation of each rotation.
// Eigen's q.normalized() keeps the sign.
Eigen::Quaterniond canonical(const Eigen::Quaterniond& q);
Vec3 rotate(const Eigen::Quaterniond& q, const Vec3& v);  // q of unit length
Eigen::Quaterniond exp_map(const Vec3& r);
Vec3 log_map(const Eigen::Quaterniond& q);  // of a unit quaternion
// The great-circle angle between the lines of sight (x axes) of a and b, in [0, π].
double view_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
Eigen::Quaterniond about_z(double a);
Eigen::Quaterniond about_y(double a);
Eigen::Quaterniond about_x(double a);

}  // namespace mavi::ptru
