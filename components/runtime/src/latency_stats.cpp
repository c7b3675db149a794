#include "mavi/runtime/latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace mavi {

LatencyStats::LatencyStats(std::size_t window) {
  window_.reserve(std::max<std::size_t>(window, 1));
}

void LatencyStats::record(Duration sample) {
  const std::size_t capacity = window_.capacity();
  if (window_.size() < capacity) {
    window_.push_back(sample.count());
  } else {
    window_[next_] = sample.count();
    next_ = (next_ + 1) % capacity;
  }
  ++count_;
  max_ = std::max(max_, sample);
}

Duration LatencyStats::percentile(double q) const {
  if (window_.empty()) return Duration{0};
  std::vector<std::int64_t> sorted = window_;
  const double clamped = std::clamp(q, 0.0, 100.0);
  // Nearest-rank definition: the smallest sample with at least q% of the samples at or below it.
  std::size_t rank = static_cast<std::size_t>(std::ceil(clamped / 100.0 * sorted.size()));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  std::nth_element(sorted.begin(), sorted.begin() + (rank - 1), sorted.end());
  return Duration(sorted[rank - 1]);
}

}  // namespace mavi
