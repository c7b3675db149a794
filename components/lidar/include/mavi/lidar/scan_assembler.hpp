#pragma once
// Whole revolutions out of RPLIDAR samples, as a sensor_msgs/LaserScan wants them.
//
// Angles: the RPLIDAR measures clockwise seen from above; ROS angles grow counter-clockwise
// (REP 103), so θ = −angle. The revolution is spread over `beams` equal bins from −π; a bin takes
// the nearest valid sample that falls into it; a bin with no valid sample (no echo, out of
// [range_min, range_max], or no sample at all) is +Inf, "nothing seen" (REP 117).
//
// Checks beyond the protocol's: within a revolution the angle must advance, by at most
// `max_step_deg` from one sample to the next, and a sample counts only once the next one confirms
// it; once the device's rhythm is learnt, a step must be one or two of its steps (±30 %) — a stray
// 5-byte pattern in garbage that passes the protocol's two check bits may land near where a sample
// is due, but then the next true sample does not follow it. A start flag counts only near 0° after
// the revolution came round to near 360°. Only whole revolutions (from one start flag to the next,
// with at least half the beams' worth of samples) come out; the partial one after a (re)start is
// dropped.
#include <cstdint>
#include <optional>
#include <vector>

#include "mavi/lidar/rplidar_protocol.hpp"

namespace mavi::lidar {

struct ScanOptions {
  int beams = 200;
  double range_min = 0.15;
  double range_max = 12.0;
  double max_step_deg = 5.0;  // a step of 1.8° at 2000 samples/s and 10 Hz
};

struct Scan {
  double angle_min = 0, angle_increment = 0;
  double scan_time = 0;       // s, start flag to start flag
  double time_increment = 0;  // s between samples
  std::vector<float> ranges;
  std::vector<float> intensities;  // the samples' quality, 0..63
  std::size_t samples = 0;
  std::size_t valid = 0;
};

class ScanAssembler {
 public:
  explicit ScanAssembler(ScanOptions options = {});
  // `now_s`: the host's time of the sample. Returns the revolution this sample closed, if any.
  std::optional<Scan> add(const Sample& s, double now_s);
  void reset();  // the device restarted: what was being assembled is dropped
  std::uint64_t rejected_samples() const { return rejected_; }
  const ScanOptions& options() const { return options_; }

 private:
  void begin(double now_s);
  bool follows(double before_deg, double after_deg) const;
  void commit(const Sample& s);
  ScanOptions options_;
  Scan current_;
  bool assembling_ = false;
  double committed_angle_deg_ = 0;
  std::vector<Sample> held_;      // candidates, until the next sample confirms one of them
  double expected_step_deg_ = 0;  // the device's rhythm, learnt from confirmed steps
  std::uint64_t steps_seen_ = 0;
  double started_s_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace mavi::lidar
