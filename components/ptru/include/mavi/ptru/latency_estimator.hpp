#pragma once
// How long the PTRU's joints take to follow their commands, measured online (pure).
//
// The servos' response is not a pure delay, but the delay that best explains it is what the
// prediction must cover: over the last `window_s`, the lag τ in [0, max_lag_s] minimizing the mean
// squared difference between the measured angles at t and the commanded ones at t − τ
// (interpolated) — a cross-correlation search in 5 ms steps. It is only updated when the commands
// moved enough to tell (a still head says nothing about the servos' delay) and no faster than the
// servos can follow (a jump would be fitted as a long delay), and it is smoothed from update to
// update.
#include <array>
#include <deque>
#include <optional>

namespace mavi::ptru {

class LatencyEstimator {
 public:
  struct Options {
    double window_s = 2.0;
    double max_lag_s = 0.3;
    double step_s = 0.005;
    double min_motion_rad = 0.05;    // the commands' range over the window needed to update
    double max_command_speed = 4.0;  // rad/s: a window with a faster command (a step: the head
                                     // jumped) shows the servos' speed limit, not their delay
    double smoothing = 0.3;          // weight of a new estimate
  };
  LatencyEstimator() : LatencyEstimator(Options{}) {}
  explicit LatencyEstimator(Options options) : options_(options) {}

  void command(double t, const std::array<double, 3>& angles);
  void measured(double t, const std::array<double, 3>& angles);
  // Re-estimates from the window; returns the current estimate (nullopt until the first one).
  std::optional<double> update();
  std::optional<double> estimate() const { return estimate_; }

 private:
  struct Sample {
    double t;
    std::array<double, 3> a;
  };
  std::optional<std::array<double, 3>> commanded_at(double t) const;
  Options options_;
  std::deque<Sample> commands_, measurements_;
  std::optional<double> estimate_;
};

}  // namespace mavi::ptru
