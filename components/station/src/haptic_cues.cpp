#include "mavi/station/haptic_cues.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::station {

std::optional<HapticCue> HapticCues::wrench(double t, double force_n) {
  if (!std::isfinite(force_n)) return std::nullopt;
  const double on = params_.contact_force_n, off = (1 - params_.hysteresis) * on;
  if (in_contact_ && force_n < off) in_contact_ = false;
  if (force_n <= on) return std::nullopt;
  if (in_contact_ && t - contact_cued_ < params_.repeat_s) return std::nullopt;
  in_contact_ = true;
  contact_cued_ = t;
  return HapticCue{"contact", std::min(1.0, force_n / (2 * on)), 150};
}

std::optional<HapticCue> HapticCues::gripper(const std::string& name, bool grasped) {
  bool& was = grasped_[name];
  const bool edge = grasped && !was;
  was = grasped;
  if (!edge) return std::nullopt;
  return HapticCue{"grasp", 0.8, 250};
}

void HapticCues::collision_state(const std::string& state) {
  slowed_ = state.rfind("slow", 0) == 0;
  if (!slowed_) slow_cued_ = -1e9;  // slowed again later: cued at once
}

std::optional<HapticCue> HapticCues::tick(double t) {
  if (!slowed_ || t - slow_cued_ < params_.repeat_s) return std::nullopt;
  slow_cued_ = t;
  return HapticCue{"slow", 0.3, 100};
}

}  // namespace mavi::station
