#include "mavi/dcm/joint_conversion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace mavi::dcm {
namespace {

constexpr double kCountsPerTurn = 4096.0;
constexpr double kRadPerSecPerUnit = 0.229 * 2.0 * std::numbers::pi / 60.0;

std::string describe(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

JointConversion::JointConversion(const DeviceSpec& servo, const JointLimits& limits)
    : spec_(servo), limits_(limits) {
  if (!servo.is_servo()) throw std::invalid_argument(servo.role + " is not a servo");
}

double JointConversion::counts_per_unit_position() const {
  // Output turns per unit: 1/(2π) per rad, or 1/lead per metre; motor turns = output · gear.
  const double output_turns_per_unit =
      spec_.is_linear() ? 1.0 / spec_.lead_m_per_rev : 1.0 / (2.0 * std::numbers::pi);
  return spec_.direction * output_turns_per_unit * spec_.gear_ratio * kCountsPerTurn;
}

double JointConversion::units_per_unit_velocity() const {
  // rad/s of the output -> rad/s of the motor -> 0.229 rpm units; m/s via the lead first.
  const double motor_rad_s_per_unit =
      spec_.is_linear() ? 2.0 * std::numbers::pi / spec_.lead_m_per_rev * spec_.gear_ratio
                        : spec_.gear_ratio;
  return spec_.direction * motor_rad_s_per_unit / kRadPerSecPerUnit;
}

double JointConversion::position(std::int64_t counts) const {
  return spec_.offset + static_cast<double>(counts) / counts_per_unit_position();
}

double JointConversion::velocity(std::int64_t units) const {
  return static_cast<double>(units) / units_per_unit_velocity();
}

std::optional<CheckedCommand> JointConversion::position_command(double q) const {
  if (!std::isfinite(q)) return std::nullopt;
  CheckedCommand c;
  double target = q;
  if (limits_.lower && target < *limits_.lower) target = *limits_.lower;
  if (limits_.upper && target > *limits_.upper) target = *limits_.upper;
  if (target != q) {
    c.clamped = true;
    c.problem = spec_.role + ": position " + describe(q) + " beyond [" +
                describe(limits_.lower.value_or(-INFINITY)) + ", " +
                describe(limits_.upper.value_or(INFINITY)) + "], clamped";
  }
  c.raw = std::llround((target - spec_.offset) * counts_per_unit_position());
  return c;
}

std::optional<CheckedCommand> JointConversion::velocity_command(double qdot) const {
  if (!std::isfinite(qdot)) return std::nullopt;
  CheckedCommand c;
  double target = qdot;
  if (limits_.velocity > 0) target = std::clamp(target, -limits_.velocity, limits_.velocity);
  if (target != qdot) {
    c.clamped = true;
    c.problem = spec_.role + ": velocity " + describe(qdot) + " beyond ±" +
                describe(limits_.velocity) + ", clamped";
  }
  c.raw = std::llround(target * units_per_unit_velocity());
  return c;
}

}  // namespace mavi::dcm
