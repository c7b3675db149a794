#pragma once
// A simulated RPLIDAR A2 behind a simulated serial line (simulated_line.hpp): it speaks the
// device's serial protocol (components/lidar/include/mavi/lidar/rplidar_protocol.hpp) to whatever
// opens the link — the lidar driver, or SLAMTEC's own tools — and measures the simulated world from
// the robot's true pose.
//
// Figures. The A2M8 reaches 8000 samples/s only in its express ("boost") modes, whose compressed
// packets fit a 115200 baud line; the standard SCAN this emulator speaks sends 5 bytes (50 bits on
// the line) per sample, so 115200 baud carries at most 2304 samples/s. It therefore samples every
// 500 µs (2000/s, the A2's standard rate, as GET_SAMPLERATE reports) at 10 Hz: 200 samples, 1.8°
// apart, per revolution. Range 0.15–12 m; σ = 2 mm + 0.5 % of the range; a sample is lost (distance
// 0) with 1 % probability, and with 50 % where the beam meets a surface at more than 75° from its
// normal (glancing, as dark or shiny surfaces do to the real one).
//
// The line: output is timed at the baud rate the driver set; a driver at another rate than 115200
// (±3 %) reads what a UART would, garbage. RESET stops the scan and prints the boot banner.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <random>
#include <string>

#include "mavi/lidar/rplidar_protocol.hpp"
#include "mavi/sim/mecanum_plant.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/simulated_line.hpp"

namespace mavi::sim {

struct LidarMount {
  double x = 0.15, y = 0.0, yaw = 0.0;  // in base_link; the device's 0° looks along its yaw
};

struct RplidarOptions {
  double scan_hz = 10.0;
  std::uint16_t sample_us = 500;
  double range_min = 0.15, range_max = 12.0;
  double noise_fixed = 0.002, noise_relative = 0.005;
  double dropout = 0.01;
  double glancing_deg = 75.0, glancing_dropout = 0.5;
  std::uint32_t baud = 115200;
  std::uint64_t seed = 1;
};

class RplidarEmulator {
 public:
  using PoseSource = std::function<Pose2D()>;  // the robot's true pose, thread-safe
  RplidarEmulator(const OccupancyMap& map, PoseSource pose, LidarMount mount,
                  RplidarOptions options, std::string link, LineKind line = LineKind::kSocket);

  // Serves until `stop`: answers requests, streams samples while scanning.
  void run(const std::atomic<bool>& stop);

  // Fault injection, from any thread: `bytes` of random garbage into the stream; a power cycle
  // (the scan stops and the banner is printed, as after RESET).
  void inject_garbage(std::size_t bytes);
  void power_cycle();

  const std::string& link_path() const { return line_->link_path(); }
  std::uint64_t samples_sent() const { return samples_sent_; }
  bool scanning() const { return scanning_; }

 private:
  void handle(const lidar::Request& r, std::chrono::steady_clock::time_point now);
  lidar::Sample measure(double device_angle_deg, const Pose2D& pose);
  void send(std::span<const std::uint8_t> bytes);
  void print_banner();

  const OccupancyMap& map_;
  PoseSource pose_;
  LidarMount mount_;
  RplidarOptions options_;
  std::unique_ptr<SimulatedLine> line_;
  lidar::RequestDecoder requests_;
  std::mt19937_64 rng_;
  std::atomic<bool> scanning_{false};
  std::chrono::steady_clock::time_point scan_started_{};
  std::uint64_t scan_samples_ = 0;  // samples of the current scan so far
  double phase_q6_ = 0;             // angle of the last sample, 1/64°
  std::atomic<std::uint64_t> samples_sent_{0};
  std::atomic<std::size_t> garbage_pending_{0};
  std::atomic<bool> power_cycle_pending_{false};
};

}  // namespace mavi::sim
