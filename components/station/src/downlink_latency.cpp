#include "mavi/station/downlink_latency.hpp"

#include <algorithm>

namespace mavi::station {

std::optional<double> DownlinkLatency::take_median(double now) {
  std::vector<double> recent;
  for (const Sample& s : samples_)
    if (s.t >= now - 1.0 && s.t <= now) recent.push_back(s.latency);
  std::erase_if(samples_, [now](const Sample& s) { return s.t <= now; });
  if (recent.empty()) return std::nullopt;
  const std::size_t mid = recent.size() / 2;
  std::nth_element(recent.begin(), recent.begin() + mid, recent.end());
  if (recent.size() % 2) return recent[mid];
  const double upper = recent[mid];
  const double lower = *std::max_element(recent.begin(), recent.begin() + mid);
  return (lower + upper) / 2;
}

}  // namespace mavi::station
