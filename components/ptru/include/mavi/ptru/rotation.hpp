#pragma once
// Unit quaternions and rotation vectors for head orientations (pure maths, header-light).
//
// Conventions: q = (w, x, y, z), Hamilton product, q·v·q⁻¹ rotates a vector from the head frame
// into the reference frame; frames as in ROS: x forward (the line of sight), y left, z up.
// The exponential map takes a rotation vector r (axis × angle) to a quaternion,
// exp(r) = (cos(|r|/2), sin(|r|/2) r/|r|), and log is its inverse with the angle in [0, π], so
// q₁ = exp(ω t) · q₀ turns q₀ at the constant angular velocity ω (in the reference frame) for t.
#include <array>
#include <cmath>

namespace mavi::ptru {

using Vec3 = std::array<double, 3>;

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

Quat operator*(const Quat& a, const Quat& b);
Quat conjugate(const Quat& q);
double norm(const Quat& q);
// Normalized, with w ≥ 0 (q and −q are the same rotation).
Quat normalized(const Quat& q);
bool finite(const Quat& q);
Vec3 rotate(const Quat& q, const Vec3& v);
Quat exp_map(const Vec3& r);
Vec3 log_map(const Quat& q);  // of a unit quaternion
// The angle of the rotation between a and b, in [0, π].
double angle_between(const Quat& a, const Quat& b);
// The great-circle angle between the lines of sight (x axes) of a and b, in [0, π].
double view_angle(const Quat& a, const Quat& b);
// Spherical interpolation from a (s = 0) to b (s = 1), the short way.
Quat slerp(const Quat& a, const Quat& b, double s);
Quat about_z(double a);
Quat about_y(double a);
Quat about_x(double a);

}  // namespace mavi::ptru
