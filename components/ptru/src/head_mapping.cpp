#include "mavi/ptru/head_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::ptru {

Eigen::Quaterniond orientation_of(const PtruAngles& a) {
  return canonical(about_z(a.pan) * about_y(a.tilt) * about_x(a.roll));
}

PtruAngles angles_of(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = canonical(q_in);
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double r00 = 1 - 2 * (y * y + z * z), r10 = 2 * (x * y + w * z), r20 = 2 * (x * z - w * y);
  const double r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  const double r01 = 2 * (x * y - w * z), r11 = 1 - 2 * (x * x + z * z);
  PtruAngles a;
  const double s = std::clamp(-r20, -1.0, 1.0);
  a.tilt = std::asin(s);
  if (std::fabs(s) > 1.0 - 1e-12) {  // gimbal lock: the free angle goes to the pan
    a.roll = 0;
    a.pan = std::atan2(-r01, r11);
  } else {
    a.pan = std::atan2(r10, r00);
    a.roll = std::atan2(r21, r22);
  }
  return a;
}

double saturate(double a, double lower, double upper, double knee) {
  const auto side = [&](double v, double limit) {  // v ≥ 0 towards a positive limit
    const double k = std::clamp(knee, 0.0, 1.0) * limit;
    const double start = limit - k;
    if (v <= start || k <= 0) return std::min(v, limit);
    return start + k * std::tanh((v - start) / k);
  };
  if (a >= 0) return upper >= 0 ? side(a, upper) : upper;
  return lower <= 0 ? -side(-a, -lower) : lower;
}

std::optional<HeadCommand> command_for(const Eigen::Quaterniond& requested,
                                       const PtruLimits& limits, const PtruAngles& current) {
  if (!requested.coeffs().allFinite()) return std::nullopt;
  const double n = requested.norm();
  if (n < 0.5 || n > 2.0) return std::nullopt;
  const Eigen::Quaterniond q = canonical(requested);
  PtruAngles wanted = angles_of(q);
  // The pan the short way round: among pan, pan ± 2π, one the joint can reach nearest to where it
  // is; if none can (the head looks behind the robot), the one whose saturated value is nearest, so
  // the head waits at the limit on its side instead of swinging to the other.
  double best = wanted.pan, best_cost = 1e9;
  for (const double turn : {0.0, 2 * M_PI, -2 * M_PI}) {
    const double candidate = wanted.pan + turn;
    const bool reachable = candidate >= limits.lower.pan && candidate <= limits.upper.pan;
    const double cost =
        (reachable ? 0.0 : 100.0) +
        std::fabs(saturate(candidate, limits.lower.pan, limits.upper.pan, limits.knee) -
                  current.pan);
    if (cost < best_cost) {
      best = candidate;
      best_cost = cost;
    }
  }
  wanted.pan = best;
  HeadCommand c;
  c.angles.pan = saturate(wanted.pan, limits.lower.pan, limits.upper.pan, limits.knee);
  c.angles.tilt = saturate(wanted.tilt, limits.lower.tilt, limits.upper.tilt, limits.knee);
  c.angles.roll = saturate(wanted.roll, limits.lower.roll, limits.upper.roll, limits.knee);
  c.achieved = orientation_of(c.angles);
  c.view_error = view_angle(q, c.achieved);
  c.rotation_error = q.angularDistance(c.achieved);
  c.saturated = c.rotation_error > 1e-9;
  return c;
}

}  // namespace mavi::ptru
