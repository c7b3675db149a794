#pragma once
// A planar pose (x, y, θ) and its group operations, in the notation of Lu & Milios (1997) and
// Kümmerle et al. (2009): a ⊕ b is b expressed in a's frame composed onto a, a ⊖ b = b⁻¹ ⊕ a
// is avoided in favour of the explicit `between(a, b) = a⁻¹ ⊕ b` (b seen from a).
#include <cmath>

namespace mavi::mapping {

// The angle brought into (−π, π].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

// a ⊕ b: the pose b, given in a's frame, in the frame a is given in.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.theta + b.theta)};
}

inline Pose2 inverse(const Pose2& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, wrap_angle(-a.theta)};
}

// a⁻¹ ⊕ b: b seen from a (the motion from a to b in a's frame).
inline Pose2 between(const Pose2& a, const Pose2& b) { return compose(inverse(a), b); }

inline bool is_finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

}  // namespace mavi::mapping
