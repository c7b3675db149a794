#include "mavi/geometry/pose2d.hpp"

namespace mavi {

Pose2D integrate(const Pose2D& p, const Twist2D& t, double dt) {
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
  return {p.x + c * bx - s * by, p.y + s * bx + c * by, wrap_angle(p.yaw + phi)};
}

}  // namespace mavi
