#include "mavi/sim/rplidar_emulator.hpp"

#include <sys/prctl.h>

#include <cmath>
#include <thread>

namespace mavi::sim {

using Clock = std::chrono::steady_clock;
using namespace lidar;

RplidarEmulator::RplidarEmulator(const OccupancyMap& map, PoseSource pose, LidarMount mount,
                                 RplidarOptions options, std::string link, LineKind line)
    : map_(map),
      pose_(std::move(pose)),
      mount_(mount),
      options_(options),
      line_(open_simulated_line(line, std::move(link), options.baud)),
      rng_(options.seed) {}

void RplidarEmulator::inject_garbage(std::size_t bytes) { garbage_pending_ += bytes; }
void RplidarEmulator::power_cycle() { power_cycle_pending_ = true; }

void RplidarEmulator::send(std::span<const std::uint8_t> bytes) {
  const std::uint32_t baud = line_->line_baud();
  if (std::fabs(static_cast<double>(baud) - options_.baud) > 0.03 * options_.baud) {
    // A UART at the wrong rate reads other bytes than were sent.
    std::vector<std::uint8_t> garbled(bytes.size());
    std::uniform_int_distribution<int> byte(0, 255);
    for (auto& b : garbled) b = static_cast<std::uint8_t>(byte(rng_));
    line_->write_all(garbled);
    return;
  }
  line_->write_all(bytes);
}

void RplidarEmulator::print_banner() {
  static const char kBanner[] =
      "RP LIDAR System.\r\nFirmware Ver 1.29 - rc0, HW Ver 6\r\nModel: 44\r\n";
  send(std::span(reinterpret_cast<const std::uint8_t*>(kBanner), sizeof kBanner - 1));
}

void RplidarEmulator::handle(const Request& r, Clock::time_point now) {
  auto respond = [&](std::uint8_t type, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> out;
    const auto d = encode_descriptor({static_cast<std::uint32_t>(data.size()), 0, type});
    out.insert(out.end(), d.begin(), d.end());
    out.insert(out.end(), data.begin(), data.end());
    send(out);
  };
  switch (static_cast<Command>(r.command)) {
    case Command::kStop:
      scanning_ = false;
      break;
    case Command::kReset:
      scanning_ = false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      print_banner();
      break;
    case Command::kScan:
    case Command::kForceScan: {
      const auto d = encode_descriptor({5, 1, kTypeScan});
      send(d);
      scanning_ = true;
      scan_started_ = now;
      scan_samples_ = 0;
      break;
    }
    case Command::kGetInfo: {
      DeviceInfo info{0x2C, 29, 1, 6, {}};  // model 0x2C: A2M8; firmware 1.29; hardware 6
      for (int i = 0; i < 16; ++i) info.serial[i] = static_cast<std::uint8_t>(0xA0 + i);
      respond(kTypeInfo, encode(info));
      break;
    }
    case Command::kGetHealth:
      respond(kTypeHealth, encode(Health{0, 0}));
      break;
    case Command::kGetSampleRate:
      respond(kTypeSampleRate, encode(SampleRate{options_.sample_us, 250}));
      break;
    default:
      break;  // the real device ignores what it does not know
  }
}

Sample RplidarEmulator::measure(double device_angle_deg, const Pose2D& pose) {
  Sample s;
  s.angle_q6 = static_cast<std::uint16_t>(std::lround(device_angle_deg * 64)) % (360 * 64);
  // Where the device is, and where its beam goes: clockwise from its front.
  const double c = std::cos(pose.yaw), sn = std::sin(pose.yaw);
  const double x = pose.x + c * mount_.x - sn * mount_.y, y = pose.y + sn * mount_.x + c * mount_.y;
  const double beam = pose.yaw + mount_.yaw - device_angle_deg * M_PI / 180.0;
  const OccupancyMap::RayHit hit = map_.cast(x, y, beam, options_.range_max);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (!hit.hit || hit.distance < options_.range_min || uniform(rng_) < options_.dropout)
    return s;  // no measurement
  // Incidence: the angle between the beam and the normal of the cell face it met.
  const double along_normal = std::fabs(hit.face_axis == 0 ? std::cos(beam) : std::sin(beam));
  if (std::acos(std::min(1.0, along_normal)) > options_.glancing_deg * M_PI / 180.0 &&
      uniform(rng_) < options_.glancing_dropout)
    return s;
  std::normal_distribution<double> noise(
      0.0, options_.noise_fixed + options_.noise_relative * hit.distance);
  const double d = std::clamp(hit.distance + noise(rng_), options_.range_min, options_.range_max);
  s.distance_q2 = static_cast<std::uint16_t>(std::lround(d * 4000));
  s.quality = 47;
  return s;
}

void RplidarEmulator::run(const std::atomic<bool>& stop) {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  // The angle advances by this much per sample, in the protocol's 1/64°; a revolution is 23040.
  const double step_q6 = 360.0 * 64 * options_.scan_hz * options_.sample_us * 1e-6;
  std::uint8_t buffer[256];
  while (!stop.load()) {
    const std::size_t n = line_->read_some(buffer, std::chrono::milliseconds(1));
    const auto now = Clock::now();
    requests_.feed(std::span(buffer, n));
    while (auto r = requests_.next()) handle(*r, now);
    if (power_cycle_pending_.exchange(false)) {
      scanning_ = false;
      print_banner();
    }
    if (const std::size_t g = garbage_pending_.exchange(0); g > 0) {
      std::vector<std::uint8_t> junk(g);
      std::uniform_int_distribution<int> byte(0, 255);
      for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng_));
      line_->write_all(junk);
    }
    if (!scanning_) continue;
    // The samples whose time has come, as the line delivers them: one every sample_us.
    const auto due = static_cast<std::uint64_t>(
        std::chrono::duration<double>(now - scan_started_).count() * 1e6 / options_.sample_us);
    if (due <= scan_samples_) continue;
    const Pose2D pose = pose_();
    std::vector<std::uint8_t> out;
    for (; scan_samples_ < due; ++scan_samples_) {
      // The first sample of each revolution carries the start flag.
      bool start = scan_samples_ == 0;
      if (scan_samples_ > 0) {
        phase_q6_ += step_q6;
        if (phase_q6_ >= 360.0 * 64 - 0.5) {
          phase_q6_ -= 360.0 * 64;
          start = true;
        }
      } else {
        phase_q6_ = 0;
      }
      Sample s = measure(std::max(0.0, phase_q6_) / 64.0, pose);
      s.start = start;
      const auto bytes = encode_sample(s);
      out.insert(out.end(), bytes.begin(), bytes.end());
    }
    samples_sent_ += out.size() / 5;
    send(out);
  }
}

}  // namespace mavi::sim
