#include "mavi/sim/mecanum_plant.hpp"

#include <cmath>
#include <utility>

namespace mavi::sim {

MecanumPlant::MecanumPlant(robot::WheelBase wheels, robot::Footprint footprint, SlipNoise slip,
                           std::uint64_t seed)
    : geometry_(std::move(wheels)), footprint_(footprint), slip_(slip), rng_(seed) {}

Twist2D MecanumPlant::floor_twist(const std::array<double, 4>& w) const {
  const double lx = geometry_.lx, ly = geometry_.ly, r = geometry_.wheel_radius;
  // One row per wheel of r·ω_i = vx + s_i·vy + (s_i·x_i − y_i)·ω (see the header).
  const double pos[4][3] = {{lx, ly, -1}, {lx, -ly, 1}, {-lx, ly, 1}, {-lx, -ly, -1}};
  double ata[3][3] = {}, atb[3] = {};
  for (int i = 0; i < 4; ++i) {
    const double row[3] = {1.0, pos[i][2], pos[i][2] * pos[i][0] - pos[i][1]};
    for (int a = 0; a < 3; ++a) {
      atb[a] += row[a] * r * w[i];
      for (int b = 0; b < 3; ++b) ata[a][b] += row[a] * row[b];
    }
  }
  // Normal equations (AᵀA) t = Aᵀb, 3 × 3, by Cramer's rule (AᵀA is well conditioned here).
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det3(ata);
  double t[3];
  for (int k = 0; k < 3; ++k) {
    double m[3][3];
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) m[a][b] = b == k ? atb[a] : ata[a][b];
    }
    t[k] = det3(m) / d;
  }
  return {t[0], t[1], t[2]};
}

bool MecanumPlant::footprint_free(const Pose2D& p, const OccupancyMap& map) const {
  // The footprint's outline, every 5 cm or so: an obstacle cannot slip between two samples.
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double hl = footprint_.half_length, hw = footprint_.half_width;
  const int nl = static_cast<int>(std::ceil(2 * hl / 0.04)),
            nw = static_cast<int>(std::ceil(2 * hw / 0.04));
  auto free_at = [&](double bx, double by) {
    return !map.blocked(p.x + c * bx - s * by, p.y + s * bx + c * by);
  };
  for (int i = 0; i <= nl; ++i) {
    const double bx = -hl + 2 * hl * i / nl;
    if (!free_at(bx, hw) || !free_at(bx, -hw)) return false;
  }
  for (int j = 0; j <= nw; ++j) {
    const double by = -hw + 2 * hw * j / nw;
    if (!free_at(hl, by) || !free_at(-hl, by)) return false;
  }
  return true;
}

bool MecanumPlant::step(const std::array<double, 4>& wheel_rad_s, double dt,
                        const OccupancyMap& map) {
  factor_age_s_ += dt;
  if (factor_age_s_ >= slip_.correlation_s) {
    factor_age_s_ = 0;
    std::normal_distribution<double> linear(1.0, slip_.linear), yaw(1.0, slip_.yaw);
    factors_ = {linear(rng_), linear(rng_), yaw(rng_)};
  }
  Twist2D t = floor_twist(wheel_rad_s);
  t.vx *= factors_[0];
  t.vy *= factors_[1] * slip_.lateral_efficiency;
  t.wz *= factors_[2];
  const Pose2D next = integrate(pose_, t, dt);
  colliding_ = !footprint_free(next, map);
  if (colliding_) {
    twist_ = {};
    return false;
  }
  pose_ = next;
  twist_ = t;
  return true;
}

}  // namespace mavi::sim
