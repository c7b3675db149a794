#include "mavi/locomotion/velocity_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::locomotion {
namespace {

double approach(double current, double target, const AxisLimits& l, double dt) {
  target = std::clamp(target, -l.max_velocity, l.max_velocity);
  // Speeding up: same sign and growing; anything else slows down first.
  const bool speeding_up = current * target > 0 ? std::fabs(target) > std::fabs(current) : current == 0;
  const double rate = speeding_up ? l.max_acceleration : l.max_deceleration;
  const double step = rate * dt;
  if (std::fabs(target - current) <= step) return target;
  // Never overshoot zero at the deceleration rate and carry on at it the other way: stop at 0.
  const double next = current + (target > current ? step : -step);
  if (!speeding_up && current != 0 && next * current < 0) return 0.0;
  return next;
}

}  // namespace

const Twist2D& VelocityLimiter::step(const Twist2D& target, double dt) {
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
