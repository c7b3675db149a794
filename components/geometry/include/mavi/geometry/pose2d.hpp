#pragma once
// The planar pose and twist of the base, shared by locomotion, mapping, planner and simulator
// (pure maths: no messages, no Eigen).
//
// Pose2D (x, y in m, yaw in rad) is a pose in some frame that every use names (odom for the
// odometry, map for the planner's requests, the grid frame inside the planner). Its group
// operations follow Lu & Milios (1997) and Kümmerle et al. (2009): a ⊕ b = compose(a, b) is b,
// given in a's frame, composed onto a; the ⊖ operator is avoided in favour of the explicit
// between(a, b) = a⁻¹ ⊕ b (b seen from a). Results keep yaw in (−π, π].
//
// Twist2D (vx, vy in m/s, wz in rad/s) is a body twist, expressed in the moving frame (base_link:
// x forward, y left, z up, REP 103).
#include <cmath>

namespace mavi {

struct Pose2D {
  double x = 0, y = 0, yaw = 0;
  friend bool operator==(const Pose2D&, const Pose2D&) = default;
};

struct Twist2D {
  double vx = 0, vy = 0, wz = 0;
  friend bool operator==(const Twist2D&, const Twist2D&) = default;
};

// The angle brought into (−π, π]. std::remainder alone gives [−π, π]: −π is moved to π, so that
// every heading has one representation.
inline double wrap_angle(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

// a ⊕ b: the pose b, given in a's frame, in the frame a is given in.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.yaw + b.yaw)};
}

// a⁻¹: the frame a was given in, seen from a (compose(a, inverse(a)) is the identity).
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, wrap_angle(-a.yaw)};
}

// a⁻¹ ⊕ b: b seen from a (the motion from a to b in a's frame).
inline Pose2D between(const Pose2D& a, const Pose2D& b) { return compose(inverse(a), b); }

inline bool is_finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}
inline bool is_finite(const Twist2D& t) {
  return std::isfinite(t.vx) && std::isfinite(t.vy) && std::isfinite(t.wz);
}

// The pose after moving from `p` with the body twist `t`, held constant for `dt` seconds: the base
// moves along an arc of a circle, integrated exactly (not Euler). The displacement in the body
// frame at the start is ∫₀^dt R(ω s)·v ds =
//     [ (sin φ · vx − (1 − cos φ) · vy) / ω,  ((1 − cos φ) · vx + sin φ · vy) / ω ],  φ = ω·dt,
// rotated into p's frame by p.yaw; it tends to v·dt as ω → 0, where the series of sin φ / ω and
// (1 − cos φ) / ω is used to keep precision.
Pose2D integrate(const Pose2D& p, const Twist2D& t, double dt);

}  // namespace mavi
