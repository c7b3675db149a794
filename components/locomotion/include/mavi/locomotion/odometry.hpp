#pragma once
// Dead reckoning of the base from its body twist, with an uncertainty that grows as it goes.
//
// Integration: over an interval the twist is taken as constant, so the base moves along an arc of
// a circle, integrated exactly (not Euler; mavi::integrate in mavi/geometry/pose2d.hpp derives it):
//     Δ(body) = [ (sin φ · vx − (1 − cos φ) · vy) / ω,  ((1 − cos φ) · vx + sin φ · vy) / ω ],
//     φ = ω·dt, rotated into the odom frame by the heading at the start; Δ → v·dt as ω → 0.
// Covariance (x, y, yaw in odom): P ← F P Fᵀ + Q, with F = ∂(pose after)/∂(pose before) =
//     [1 0 −Δy; 0 1 Δx; 0 0 1] (Δ: the step in odom) — a heading error swings the step — and
//     Q = diag(k_d·Δs, k_d·Δs, k_θ·|Δθ| + k_dθ·Δs): slip grows with distance Δs and rotation |Δθ|.
#include <array>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/locomotion/mecanum_kinematics.hpp"

namespace mavi::locomotion {

struct OdometryNoise {
  double position_per_m = 0.0004;  // k_d, m² per m travelled (2 cm per m, 1 σ)
  double yaw_per_rad = 0.0025;     // k_θ, rad² per rad turned (5 % of the rotation)
  double yaw_per_m = 0.0001;       // k_dθ, rad² per m travelled
};

class Odometry {
 public:
  explicit Odometry(OdometryNoise noise = {}) : noise_(noise) {}
  void update(const Twist2D& t, double dt);
  void reset(const Pose2D& p = {});

  const Pose2D& pose() const { return pose_; }
  const std::array<double, 9>& covariance() const { return p_; }  // row-major, x y yaw
  double distance() const { return distance_; }                   // travelled, m

 private:
  OdometryNoise noise_;
  Pose2D pose_;
  std::array<double, 9> p_{};
  double distance_ = 0;
};

}  // namespace mavi::locomotion
