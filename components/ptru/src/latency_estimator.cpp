#include "mavi/ptru/latency_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavi::ptru {

void LatencyEstimator::command(double t, const std::array<double, 3>& a) {
  if (!commands_.empty() && t <= commands_.back().t) return;
  commands_.push_back({t, a});
  while (!commands_.empty() && t - commands_.front().t > options_.window_s + options_.max_lag_s)
    commands_.pop_front();
}

void LatencyEstimator::measured(double t, const std::array<double, 3>& a) {
  if (!measurements_.empty() && t <= measurements_.back().t) return;
  measurements_.push_back({t, a});
  while (!measurements_.empty() && t - measurements_.front().t > options_.window_s)
    measurements_.pop_front();
}

std::optional<std::array<double, 3>> LatencyEstimator::commanded_at(double t) const {
  if (commands_.size() < 2 || t < commands_.front().t || t > commands_.back().t)
    return std::nullopt;
  const auto it = std::upper_bound(commands_.begin(), commands_.end(), t,
                                   [](double v, const Sample& s) { return v < s.t; });
  if (it == commands_.end()) return commands_.back().a;
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double f = (t - a.t) / (b.t - a.t);
  return std::array<double, 3>{a.a[0] + f * (b.a[0] - a.a[0]), a.a[1] + f * (b.a[1] - a.a[1]),
                               a.a[2] + f * (b.a[2] - a.a[2])};
}

std::optional<double> LatencyEstimator::update() {
  if (commands_.size() < 10 || measurements_.size() < 10) return estimate_;
  // Enough motion in the window to tell a delay?
  double range = 0;
  for (int k = 0; k < 3; ++k) {
    double lo = 1e9, hi = -1e9;
    for (const Sample& s : commands_) {
      lo = std::min(lo, s.a[static_cast<std::size_t>(k)]);
      hi = std::max(hi, s.a[static_cast<std::size_t>(k)]);
    }
    range = std::max(range, hi - lo);
  }
  if (range < options_.min_motion_rad) return estimate_;
  for (std::size_t i = 1; i < commands_.size(); ++i) {
    const double dt = commands_[i].t - commands_[i - 1].t;
    for (std::size_t k = 0; k < 3; ++k) {
      if (std::fabs(commands_[i].a[k] - commands_[i - 1].a[k]) > options_.max_command_speed * dt)
        return estimate_;
    }
  }
  double best = std::numeric_limits<double>::infinity(), best_lag = 0;
  for (double lag = 0; lag <= options_.max_lag_s + 1e-12; lag += options_.step_s) {
    double sum = 0;
    int n = 0;
    for (const Sample& m : measurements_) {
      const auto c = commanded_at(m.t - lag);
      if (!c) continue;
      for (int k = 0; k < 3; ++k)
        sum += std::pow(m.a[static_cast<std::size_t>(k)] - (*c)[static_cast<std::size_t>(k)], 2);
      ++n;
    }
    if (n < 10) continue;
    if (sum / n < best) {
      best = sum / n;
      best_lag = lag;
    }
  }
  if (!std::isfinite(best)) return estimate_;
  estimate_ =
      estimate_ ? (1 - options_.smoothing) * *estimate_ + options_.smoothing * best_lag : best_lag;
  return estimate_;
}

}  // namespace mavi::ptru
