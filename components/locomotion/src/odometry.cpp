#include "mavi/locomotion/odometry.hpp"

#include <cmath>

namespace mavi::locomotion {

Pose2D integrate_arc(const Pose2D& p, const Twist2D& t, double dt) {
  const double phi = t.wz * dt;
  double sx, cx;  // sin φ / ω and (1 − cos φ) / ω, by their series near ω = 0
  if (std::fabs(phi) < 1e-6) {
    sx = dt * (1 - phi * phi / 6);
    cx = dt * (phi / 2);
  } else {
    sx = std::sin(phi) / t.wz;
    cx = (1 - std::cos(phi)) / t.wz;
  }
  const double bx = sx * t.vx - cx * t.vy, by = cx * t.vx + sx * t.vy;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return {p.x + c * bx - s * by, p.y + s * bx + c * by, std::remainder(p.yaw + phi, 2 * M_PI)};
}

void Odometry::update(const Twist2D& t, double dt) {
  if (!(dt > 0)) return;
  const Pose2D next = integrate_arc(pose_, t, dt);
  const double dx = next.x - pose_.x, dy = next.y - pose_.y;
  const double ds = std::hypot(dx, dy), dtheta = std::fabs(t.wz * dt);
  // P ← F P Fᵀ + Q with F = [1 0 −dy; 0 1 dx; 0 0 1].
  const std::array<double, 9> F{1, 0, -dy, 0, 1, dx, 0, 0, 1};
  std::array<double, 9> fp{}, fpf{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) fp[3 * i + j] += F[3 * i + k] * p_[3 * k + j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) fpf[3 * i + j] += fp[3 * i + k] * F[3 * j + k];
    }
  }
  fpf[0] += noise_.position_per_m * ds;
  fpf[4] += noise_.position_per_m * ds;
  fpf[8] += noise_.yaw_per_rad * dtheta + noise_.yaw_per_m * ds;
  p_ = fpf;
  pose_ = next;
  distance_ += ds;
}

void Odometry::reset(const Pose2D& p) {
  pose_ = p;
  p_ = {};
  distance_ = 0;
}

}  // namespace mavi::locomotion
