#include "mavi/locomotion/odometry.hpp"

#include <cmath>

namespace mavi::locomotion {

void Odometry::update(const Twist2D& t, double dt) {
  if (!(dt > 0)) return;
  const Pose2D next = integrate(pose_, t, dt);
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
