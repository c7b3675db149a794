#pragma once
// Raw MX-106(2.0) units <-> joint values in SI units, from a servo's bus layout entry (the units)
// and its joint's limits (from the robot description, joint_limits.hpp).
//
//   rotary joint:  q [rad] = offset + direction · counts · (2π / 4096) / gear_ratio
//   linear joint:  q [m]   = offset + direction · counts / 4096 / gear_ratio · lead
//   velocity:      q̇       = direction · units · (0.229 rpm = 0.023981 rad/s) / gear_ratio
//                            (· lead / 2π for a linear joint)
//   current:       I [A]   = units · 3.36 mA   (signed as the motor; joint_states multiplies by
//   direction)
//
// Commands are checked before they can reach a servo: NaN or Inf is rejected; a value beyond the
// joint's position or velocity limits is clamped and reported.
#include <cstdint>
#include <optional>
#include <string>

#include "mavi/dcm/bus_layout.hpp"
#include "mavi/dcm/joint_limits.hpp"

namespace mavi::dcm {

struct CheckedCommand {
  std::int64_t raw = 0;  // ready for the control table
  bool clamped = false;  // the request was beyond a limit
  std::string problem;   // empty unless rejected or clamped
};

class JointConversion {
 public:
  // Throws std::invalid_argument for a sensor. Empty limits: nothing is clamped (a conversion that
  // only reads, as the simulator's).
  JointConversion(const DeviceSpec& servo, const JointLimits& limits);

  const JointLimits& limits() const { return limits_; }

  double position(std::int64_t counts) const;
  double velocity(std::int64_t units) const;
  static double current_a(std::int64_t units) { return static_cast<double>(units) * 0.00336; }

  // Nothing if the command is not finite (the caller keeps the previous goal and reports it).
  std::optional<CheckedCommand> position_command(double q) const;
  std::optional<CheckedCommand> velocity_command(double qdot) const;

 private:
  double counts_per_unit_position() const;  // counts per rad (or per m)
  double units_per_unit_velocity() const;   // velocity units per rad/s (or per m/s)
  const DeviceSpec spec_;
  const JointLimits limits_;
};

}  // namespace mavi::dcm
