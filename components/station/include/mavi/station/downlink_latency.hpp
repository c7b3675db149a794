#pragma once
// The video's capture-to-paint latency, as the driver's page reports each painted frame
// (`painted`: paint − stamp, both on the station's clock): the median over the last second, once a
// second, on headset/downlink_latency, the horizon the PTRU's head prediction adds. The median,
// not the mean: one frame held up by a garbage collection in the page must not shift the horizon.
#include <optional>
#include <vector>

namespace mavi::station {

class DownlinkLatency {
 public:
  // A painted frame: `latency` s, reported at `t`.
  void add(double t, double latency) { samples_.push_back({t, latency}); }

  // The median of the samples of [now − 1 s, now], which are then dropped with any older;
  // nullopt when there were none.
  std::optional<double> take_median(double now);

 private:
  struct Sample {
    double t, latency;
  };
  std::vector<Sample> samples_;
};

}  // namespace mavi::station
