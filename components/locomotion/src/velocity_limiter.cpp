#include "mavi/locomotion/velocity_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::locomotion {
namespace {

double approach(double current, double target, const AxisLimits& l, double dt) {
  // Speeding up: same sign and growing; anything else slows down first.
  const bool speeding_up =
      current * target > 0 ? std::fabs(target) > std::fabs(current) : current == 0;
  const double rate = speeding_up ? l.max_acceleration : l.max_deceleration;
  const double step = rate * dt;
  if (std::fabs(target - current) <= step) return target;
  // Never overshoot zero at the deceleration rate and carry on at it the other way: stop at 0.
  const double next = current + (target > current ? step : -step);
  if (!speeding_up && current != 0 && next * current < 0) return 0.0;
  return next;
}

}  // namespace

Twist2D VelocityLimiter::within_speed_limits(const Twist2D& t) const {
  // One factor for all axes, so that the commanded direction (and turn) is kept.
  double factor = 1.0;
  const double v[3] = {t.vx, t.vy, t.wz};
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(v[i]) > limits_[static_cast<std::size_t>(i)].max_velocity) {
      factor =
          std::min(factor, limits_[static_cast<std::size_t>(i)].max_velocity / std::fabs(v[i]));
    }
  }
  return {t.vx * factor, t.vy * factor, t.wz * factor};
}

const Twist2D& VelocityLimiter::step(const Twist2D& command, double dt) {
  const Twist2D target = within_speed_limits(command);
  current_.vx = approach(current_.vx, target.vx, limits_[0], dt);
  current_.vy = approach(current_.vy, target.vy, limits_[1], dt);
  current_.wz = approach(current_.wz, target.wz, limits_[2], dt);
  return current_;
}

double VelocityLimiter::longest_stop_s() const {
  double t = 0;
  for (const auto& l : limits_) t = std::max(t, l.max_velocity / l.max_deceleration);
  return t;
}

}  // namespace mavi::locomotion
