#include "mavi/locomotion/yaw_fusion.hpp"

#include <cmath>

namespace mavi::locomotion {

void YawRateFusion::gyro(double wz, bool standstill, double now_s) {
  if (!std::isfinite(wz)) return;
  if (standstill) bias_ += options_.bias_gain * (wz - bias_);
  last_gyro_ = wz;
  last_gyro_s_ = now_s;
}

bool YawRateFusion::gyro_fresh(double now_s) const {
  return last_gyro_ && now_s - last_gyro_s_ <= options_.stale_after_s;
}

double YawRateFusion::rate(double wheel_wz, double now_s) const {
  if (!gyro_fresh(now_s)) return wheel_wz;
  return options_.gyro_weight * (*last_gyro_ - bias_) + (1 - options_.gyro_weight) * wheel_wz;
}

}  // namespace mavi::locomotion
