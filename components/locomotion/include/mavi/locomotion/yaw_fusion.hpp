#pragma once
// The yaw rate of the base, from the wheels and the body IMU's gyro (a complementary filter).
//
// Why: the wheels' yaw rate, ω_w = r(−ω_FL + ω_FR − ω_RL + ω_RR)/(4k), is wrong by whatever the
// rollers slip, and that error integrates into the heading and from there into every later
// position. The gyro measures the true rotation, ω_g = ω + b + noise, with a bias b that drifts
// slowly. So:
//   - at standstill (all wheels still: the true rate is 0) the bias is learnt, b ← b + g·(ω_g − b);
//   - in motion the yaw rate is ω = α·(ω_g − b) + (1 − α)·ω_w: mostly the gyro, the wheels' small
//     share keeping a gyro scale error from going unchecked;
//   - a gyro older than `stale_after_s` (the IMU stopped answering) leaves the wheels alone.
#include <optional>

namespace mavi::locomotion {

struct YawFusionOptions {
  double gyro_weight = 0.98;  // α
  double bias_gain = 0.02;    // g, per gyro sample at standstill
  double stale_after_s = 0.05;
};

class YawRateFusion {
 public:
  explicit YawRateFusion(YawFusionOptions options = {}) : options_(options) {}
  // A gyro sample (rad/s about z) at `now_s`; `standstill`: the wheels say the base is still.
  void gyro(double wz, bool standstill, double now_s);
  double rate(double wheel_wz, double now_s) const;  // the fused yaw rate
  bool gyro_fresh(double now_s) const;
  double bias() const { return bias_; }

 private:
  YawFusionOptions options_;
  std::optional<double> last_gyro_;
  double last_gyro_s_ = -1e9;
  double bias_ = 0;
};

}  // namespace mavi::locomotion
