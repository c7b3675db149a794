#include "mavi/dcm/joint_goals.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mavi::dcm {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

JointGoals::JointGoals(const BusLayout& layout, const JointLimitsByName& limits) {
  for (const DeviceSpec& d : layout.devices) {
    if (d.is_servo()) servos_.push_back(ServoGoal{&d, JointConversion(d, limits_of(limits, d))});
  }
}

ServoGoal* JointGoals::by_id(std::uint8_t id) {
  for (auto& s : servos_) {
    if (s.spec->id == id) return &s;
  }
  return nullptr;
}

ServoGoal* JointGoals::by_name(const std::string& name) {
  for (auto& s : servos_) {
    if (s.spec->role == name) return &s;
  }
  return nullptr;
}

JointGoals::Outcome JointGoals::apply(const JointCommandView& c, std::chrono::nanoseconds now) {
  Outcome out;
  auto reject_all = [&](std::string why) {
    out.rejected = c.names.size();
    out.problems.push_back("command rejected: " + std::move(why));
    return out;
  };
  if (c.mode != static_cast<std::uint8_t>(CommandMode::kPosition) &&
      c.mode != static_cast<std::uint8_t>(CommandMode::kVelocity)) {
    return reject_all("unknown mode " + std::to_string(c.mode) + " (0 position, 1 velocity)");
  }
  const bool position_mode = c.mode == static_cast<std::uint8_t>(CommandMode::kPosition);
  const std::size_t n = c.names.size();
  auto sized = [n](std::span<const double> values) { return values.empty() || values.size() == n; };
  if (position_mode && c.positions.size() != n) {
    return reject_all(std::to_string(c.positions.size()) + " positions for " + std::to_string(n) +
                      " names");
  }
  if (!position_mode && c.velocities.size() != n) {
    return reject_all(std::to_string(c.velocities.size()) + " velocities for " + std::to_string(n) +
                      " names");
  }
  if (!sized(c.velocities) || !sized(c.efforts) || (!position_mode && !c.positions.empty())) {
    return reject_all(
        "velocity/effort arrays must be empty or one value per name; position must be empty in "
        "velocity mode");
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (c.names[i] == c.names[j]) return reject_all("joint '" + c.names[i] + "' named twice");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& name = c.names[i];
    ServoGoal* servo = by_name(name);
    auto reject = [&](const std::string& why) {
      ++out.rejected;
      out.problems.push_back(name + ": " + why + ", rejected");
    };
    if (!servo) {
      reject("no such joint on the bus");
      continue;
    }
    if (servo->velocity_joint() == position_mode) {
      reject(std::string("is a ") + (position_mode ? "velocity" : "position") +
             " joint, the command is in " + (position_mode ? "position" : "velocity") + " mode");
      continue;
    }
    bool clamped = false;
    auto note = [&](const CheckedCommand& checked) {
      if (checked.clamped) {
        clamped = true;
        out.problems.push_back(checked.problem);
      }
    };
    if (position_mode) {
      const auto goal = servo->conversion.position_command(c.positions[i]);
      if (!goal) {
        reject("position " + number(c.positions[i]) + " is not finite");
        continue;
      }
      std::optional<std::int64_t> profile, current;
      if (!c.velocities.empty()) {
        // A speed limit of the move: its magnitude, at least one unit (0 would mean "unlimited").
        const double v = c.velocities[i];
        const auto checked = servo->conversion.velocity_command(std::fabs(v));
        if (!checked || v == 0) {
          reject("speed limit " + number(v) + " is not a finite non-zero speed");
          continue;
        }
        note(*checked);
        profile = std::clamp<std::int64_t>(std::llabs(checked->raw), 1, kMaxVelocityUnits);
      }
      if (!c.efforts.empty()) {
        const double amps = c.efforts[i];
        if (*servo->spec->mode != OperatingMode::kCurrentBasedPosition) {
          reject("a current limit applies to current-based position joints only");
          continue;
        }
        if (!std::isfinite(amps) || amps < 0) {
          reject("current limit " + number(amps) + " A is not a finite value >= 0");
          continue;
        }
        // The servo's Current Limit, as configured from the layout: the servo would refuse a Goal
        // Current beyond it, so it is clamped to it here (and reported). Compared before rounding,
        // so that no value can overflow the conversion.
        const std::int64_t ceiling =
            servo->spec->max_current > 0
                ? std::clamp<std::int64_t>(
                      std::llround(servo->spec->max_current / kAmpsPerCurrentUnit), 1,
                      kMaxCurrentUnits)
                : kMaxCurrentUnits;
        if (amps < 0.5 * kAmpsPerCurrentUnit) {
          reject("current limit " + number(amps) + " A rounds to 0: the joint would go limp");
          continue;
        }
        auto units = amps > static_cast<double>(ceiling) * kAmpsPerCurrentUnit
                         ? ceiling + 1
                         : static_cast<std::int64_t>(std::llround(amps / kAmpsPerCurrentUnit));
        if (units > ceiling) {
          clamped = true;
          out.problems.push_back(name + ": current limit " + number(amps) + " A beyond " +
                                 number(static_cast<double>(ceiling) * kAmpsPerCurrentUnit) +
                                 " A, clamped");
          units = ceiling;
        }
        current = units;
      }
      note(*goal);
      servo->goal = goal->raw;
      if (profile && profile != servo->profile_velocity) {
        servo->profile_velocity = profile;
        servo->profile_dirty = true;
      }
      if (current && current != servo->goal_current) {
        servo->goal_current = current;
        servo->current_dirty = true;
      }
    } else {
      const auto goal = servo->conversion.velocity_command(c.velocities[i]);
      if (!goal) {
        reject("velocity " + number(c.velocities[i]) + " is not finite");
        continue;
      }
      note(*goal);
      std::int64_t raw = goal->raw;
      if (std::llabs(raw) > kMaxVelocityUnits) {
        clamped = true;
        out.problems.push_back(name + ": velocity " + number(c.velocities[i]) +
                               " beyond the servo's limit, clamped");
        raw = std::clamp(raw, -kMaxVelocityUnits, kMaxVelocityUnits);
      }
      servo->goal = raw;
      servo->watchdog_stopped = false;
    }
    servo->last_command = now;
    ++out.accepted;
    if (clamped) ++out.clamped;
  }
  return out;
}

std::vector<std::string> JointGoals::enforce_watchdog(std::chrono::nanoseconds now,
                                                      std::chrono::nanoseconds timeout) {
  std::vector<std::string> stopped;
  for (auto& s : servos_) {
    if (!s.velocity_joint() || s.watchdog_stopped || !s.goal || *s.goal == 0) continue;
    if (now - s.last_command > timeout) {
      s.goal = 0;
      s.watchdog_stopped = true;
      stopped.push_back(s.spec->role);
    }
  }
  return stopped;
}

}  // namespace mavi::dcm
