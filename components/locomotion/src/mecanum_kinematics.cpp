#include "mavi/locomotion/mecanum_kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::locomotion {

WheelSpeeds inverse_kinematics(const MecanumGeometry& g, const Twist2D& t) {
  const double k = g.lx + g.ly, r = g.wheel_radius;
  return {(t.vx - t.vy - k * t.wz) / r, (t.vx + t.vy + k * t.wz) / r, (t.vx + t.vy - k * t.wz) / r,
          (t.vx - t.vy + k * t.wz) / r};
}

Twist2D forward_kinematics(const MecanumGeometry& g, const WheelSpeeds& w) {
  const double k = g.lx + g.ly, r = g.wheel_radius;
  return {r * (w[0] + w[1] + w[2] + w[3]) / 4, r * (-w[0] + w[1] + w[2] - w[3]) / 4,
          r * (-w[0] + w[1] - w[2] + w[3]) / (4 * k)};
}

WheelSpeeds complete_from_three(const WheelSpeeds& w, int missing) {
  WheelSpeeds out = w;
  // ω_FL + ω_FR − ω_RL − ω_RR = 0, solved for the missing one.
  switch (missing) {
    case 0:
      out[0] = w[2] + w[3] - w[1];
      break;
    case 1:
      out[1] = w[2] + w[3] - w[0];
      break;
    case 2:
      out[2] = w[0] + w[1] - w[3];
      break;
    case 3:
      out[3] = w[0] + w[1] - w[2];
      break;
    default:
      break;
  }
  return out;
}

double saturate(WheelSpeeds& w, double max_wheel_speed) {
  double largest = 0;
  for (double v : w) largest = std::max(largest, std::fabs(v));
  if (largest <= max_wheel_speed || largest == 0) return 1.0;
  const double factor = max_wheel_speed / largest;
  for (double& v : w) v *= factor;
  return factor;
}

}  // namespace mavi::locomotion
