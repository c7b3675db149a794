#pragma once
// The goals the DCM sends to its servos, set from joint commands by joint name in SI units.
//
// Every entry of a command is checked before it can reach a servo: an unknown joint name, a joint
// of the other mode family (a velocity goal for the elbow, a position goal for a wheel), NaN or
// Inf, or arrays of mismatched lengths reject the entry (or the whole command, when it cannot be
// read) and report why; a value beyond the joint's limits is clamped and reported. A rejected
// entry leaves the previous goal untouched.
//
// Watchdog: a velocity joint (a wheel) whose last accepted command is older than the timeout gets
// goal 0 — a remote user whose link drops must not leave the base driving.
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mavi/dcm/bus_layout.hpp"
#include "mavi/dcm/joint_conversion.hpp"

namespace mavi::dcm {

enum class CommandMode : std::uint8_t {
  kPosition = 0,
  kVelocity = 1
};  // as mavi_msgs/JointCommand

struct JointCommandView {
  std::uint8_t mode = 0;
  std::span<const std::string> names;
  std::span<const double> positions;
  std::span<const double> velocities;  // position mode: optional speed limit of the move
  std::span<const double> efforts;     // position mode: optional current limit in A
};

struct ServoGoal {
  const DeviceSpec* spec = nullptr;
  JointConversion conversion;
  std::optional<std::int64_t> goal;              // goal position counts, or goal velocity units
  std::optional<std::int64_t> profile_velocity;  // to be written when `profile_dirty`
  std::optional<std::int64_t> goal_current;      // to be written when `current_dirty`
  bool profile_dirty = false;
  bool current_dirty = false;
  std::chrono::nanoseconds last_command{0};
  bool watchdog_stopped = false;
  bool velocity_joint() const { return *spec->mode == OperatingMode::kVelocity; }
};

class JointGoals {
 public:
  // `limits`: of every servo's joint (joint_limits.hpp); std::invalid_argument if one is missing.
  JointGoals(const BusLayout& layout, const JointLimitsByName& limits);

  struct Outcome {
    std::size_t accepted = 0;
    std::size_t rejected = 0;
    std::size_t clamped = 0;
    std::vector<std::string> problems;  // one line each, naming the joint and the value
  };
  Outcome apply(const JointCommandView& command, std::chrono::nanoseconds now);

  // Velocity joints without an accepted command for longer than `timeout` get goal 0. Returns the
  // names of the joints stopped just now.
  std::vector<std::string> enforce_watchdog(std::chrono::nanoseconds now,
                                            std::chrono::nanoseconds timeout);

  std::vector<ServoGoal>& servos() { return servos_; }
  const std::vector<ServoGoal>& servos() const { return servos_; }
  ServoGoal* by_id(std::uint8_t id);
  ServoGoal* by_name(const std::string& name);

 private:
  std::vector<ServoGoal> servos_;
};

// The MX-106(2.0) raw bounds the goals are held to whatever the layout and the limits say.
inline constexpr std::int64_t kMaxVelocityUnits = 1023;
inline constexpr std::int64_t kMaxCurrentUnits = 2047;
inline constexpr double kAmpsPerCurrentUnit = 0.00336;

}  // namespace mavi::dcm
