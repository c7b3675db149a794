#include "mavi/lidar/scan_assembler.hpp"

#include <cmath>
#include <limits>

namespace mavi::lidar {

ScanAssembler::ScanAssembler(ScanOptions options) : options_(options) { reset(); }

void ScanAssembler::reset() {
  assembling_ = false;
  held_.clear();
  current_ = {};
}

void ScanAssembler::begin(double now_s) {
  current_ = {};
  current_.angle_min = -M_PI;
  current_.angle_increment = 2 * M_PI / options_.beams;
  current_.ranges.assign(static_cast<std::size_t>(options_.beams),
                         std::numeric_limits<float>::infinity());
  current_.intensities.assign(static_cast<std::size_t>(options_.beams), 0.0f);
  started_s_ = now_s;
  assembling_ = true;
}

bool ScanAssembler::follows(double before_deg, double after_deg) const {
  const double step = after_deg - before_deg;
  if (!(step > 0 && step <= options_.max_step_deg)) return false;
  if (steps_seen_ < 10) return true;  // the step is not known yet
  // One or two steps of the device's rhythm (a sample may be lost), within 30 %.
  const double k = std::round(step / expected_step_deg_);
  return k >= 1 && k <= 2 && std::fabs(step / expected_step_deg_ - k) <= 0.3;
}

void ScanAssembler::commit(const Sample& s) {
  ++current_.samples;
  const double d = s.distance_m();
  if (s.distance_q2 == 0 || d < options_.range_min || d > options_.range_max) return;
  // Bin i holds the beam at angle_min + i · increment: the nearest bin centre.
  const double theta =
      std::remainder(-s.angle_deg() * M_PI / 180.0, 2 * M_PI);  // counter-clockwise
  auto bin = static_cast<int>(std::lround((theta - current_.angle_min) / current_.angle_increment));
  bin = ((bin % options_.beams) + options_.beams) % options_.beams;
  float& range = current_.ranges[static_cast<std::size_t>(bin)];
  if (!(range <= d)) {
    if (std::isinf(range)) ++current_.valid;
    range = static_cast<float>(d);
    current_.intensities[static_cast<std::size_t>(bin)] = s.quality;
  }
}

std::optional<Scan> ScanAssembler::add(const Sample& s, double now_s) {
  const double angle = s.angle_deg();
  std::optional<Scan> finished;
  // A revolution may also begin without its flag (that sample's flag byte was hit): the angle came
  // round past 360° by one step.
  const double last_angle = held_.empty() ? committed_angle_deg_ : held_.back().angle_deg();
  const bool wrapped = assembling_ && !s.start && follows(last_angle, angle + 360.0);
  if (s.start || wrapped) {
    // A new revolution starts near 0° right after the last one came round to near 360°; a start
    // flag anywhere else is not the device's.
    if (assembling_ &&
        (angle > options_.max_step_deg || last_angle < 360.0 - 2 * options_.max_step_deg)) {
      ++rejected_;
      return std::nullopt;
    }
    if (assembling_) {
      if (!held_.empty()) commit(held_.front());
      if (current_.samples * 2 >= static_cast<std::size_t>(options_.beams)) {
        current_.scan_time = now_s - started_s_;
        current_.time_increment =
            current_.samples > 0 ? current_.scan_time / static_cast<double>(current_.samples) : 0;
        finished = std::move(current_);
      }
    }
    begin(now_s);
    held_.assign(1, s);  // the start sample, confirmed by the next one like any other
    committed_angle_deg_ = angle - options_.max_step_deg / 2;
    return finished;
  }
  if (!assembling_) return std::nullopt;  // waiting for the first start flag
  // A sample counts once the next one confirms it: a stray pattern in garbage that passes the
  // protocol's checks may land near where a sample is due, but then the next true sample does not
  // follow it as well as it follows the true one. Up to two candidates wait for that decision.
  const Sample* best = nullptr;
  double best_error = 1e9;
  for (const Sample& c : held_) {
    if (!follows(c.angle_deg(), angle)) continue;
    const double step = angle - c.angle_deg();
    const double error =
        steps_seen_ < 10
            ? 0
            : std::fabs(step - expected_step_deg_ * std::round(step / expected_step_deg_));
    if (error < best_error) {
      best = &c;
      best_error = error;
    }
  }
  if (best) {
    const Sample confirmed = *best;
    rejected_ += held_.size() - 1;
    commit(confirmed);
    const double step = angle - confirmed.angle_deg();
    if (step <= 1.5 * expected_step_deg_ || steps_seen_ < 10) {
      expected_step_deg_ = steps_seen_ == 0 ? step : 0.9 * expected_step_deg_ + 0.1 * step;
      ++steps_seen_;
    }
    committed_angle_deg_ = confirmed.angle_deg();
    held_.assign(1, s);
  } else if (follows(committed_angle_deg_, angle)) {
    if (held_.size() >= 2) {
      held_.erase(held_.begin());
      ++rejected_;
    }
    held_.push_back(s);
  } else {
    ++rejected_;
  }
  return finished;
}

}  // namespace mavi::lidar
