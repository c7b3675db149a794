#pragma once
// Limits on the body twist, per axis (x, y, yaw): a speed, an acceleration (speeding up) and a
// deceleration (slowing down, or reversing through zero). A command beyond an axis' speed is
// scaled down as a whole (all axes by one factor), so its direction is kept; each call then moves
// the current twist towards it by at most what the limits allow in dt, so a stop is a ramp down at
// the deceleration limit, never a jump.
#include <array>

#include "mavi/locomotion/mecanum_kinematics.hpp"

namespace mavi::locomotion {

struct AxisLimits {
  double max_velocity = 0.5;      // m/s or rad/s
  double max_acceleration = 0.5;  // per s
  double max_deceleration = 1.0;  // per s
};

class VelocityLimiter {
 public:
  explicit VelocityLimiter(std::array<AxisLimits, 3> limits) : limits_(limits) {}
  const Twist2D& step(const Twist2D& target, double dt);
  const Twist2D& current() const { return current_; }
  void set_current(const Twist2D& t) { current_ = t; }
  // The time a stop from the limits' top speeds takes, the longest over the axes.
  double longest_stop_s() const;
  Twist2D within_speed_limits(const Twist2D& command) const;

 private:
  std::array<AxisLimits, 3> limits_;
  Twist2D current_;
};

}  // namespace mavi::locomotion
