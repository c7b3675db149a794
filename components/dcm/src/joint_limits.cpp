#include "mavi/dcm/joint_limits.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "mavi/robot/robot_description.hpp"

namespace mavi::dcm {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

bool positional(OperatingMode mode) {
  return mode == OperatingMode::kPosition || mode == OperatingMode::kExtendedPosition ||
         mode == OperatingMode::kCurrentBasedPosition;
}

}  // namespace

JointLimitsByName joint_limits(const BusLayout& layout, const robot::RobotDescription& robot) {
  JointLimitsByName out;
  for (const DeviceSpec& s : layout.devices) {
    if (!s.is_servo()) continue;
    const std::string servo = layout.source + ": servo id " + std::to_string(s.id);
    auto fail = [&](const std::string& what) {
      throw BusLayoutError(servo + " drives joint '" + s.role + "', " + what);
    };
    const robot::Joint* joint = robot.find_joint(s.role);
    if (!joint) fail("which the robot description " + robot.source() + " does not have");
    const std::string in_urdf = " in " + robot.source();
    using robot::JointType;
    if (s.is_linear() && joint->type != JointType::kPrismatic)
      fail("a " + std::string(robot::to_string(joint->type)) + " joint" + in_urdf +
           ", but the servo is linear (lead_m_per_rev): it needs a prismatic joint");
    if (!s.is_linear() && joint->type != JointType::kRevolute &&
        joint->type != JointType::kContinuous)
      fail("a " + std::string(robot::to_string(joint->type)) + " joint" + in_urdf +
           ", but the servo turns it: it needs a revolute or continuous joint");
    JointLimits limits;
    limits.lower = joint->lower;
    limits.upper = joint->upper;
    limits.velocity = joint->velocity;
    if (positional(*s.mode) && !(limits.lower && limits.upper))
      fail("which has no position limits" + in_urdf + ", but the servo is position-controlled");
    // The servo's own ceiling: Velocity Limit 1023 × 0.229 rpm at the motor.
    const double motor_rad_s = limits.velocity * s.gear_ratio *
                               (s.is_linear() ? 2 * std::numbers::pi / s.lead_m_per_rev : 1.0);
    const double ceiling = 1023 * 0.229 * 2 * std::numbers::pi / 60;
    if (motor_rad_s > ceiling)
      fail("whose velocity limit " + number(limits.velocity) + in_urdf + " needs " +
           number(motor_rad_s) + " rad/s at the motor, beyond the MX-106's " + number(ceiling) +
           " rad/s");
    out[s.role] = limits;
  }
  return out;
}

void require_wheel_servos(const BusLayout& layout, const robot::RobotDescription& robot) {
  const robot::WheelBase* base = nullptr;
  try {
    base = &robot.wheel_base();
  } catch (const robot::RobotDescriptionError&) {
    return;  // no Mecanum base: no wheel for locomotion to command
  }
  for (const std::string& wheel : base->joints) {
    const DeviceSpec* s = layout.by_role(wheel);
    const std::string why = !s || !s->is_servo() ? "the layout has no servo for it"
                            : *s->mode != OperatingMode::kVelocity
                                ? "servo id " + std::to_string(s->id) + " is not in velocity mode"
                                : "";
    if (why.empty()) continue;
    throw BusLayoutError(layout.source + ": no velocity-mode servo drives the Mecanum wheel '" +
                         wheel + "' of the robot description " + robot.source() + " (" + why +
                         "): the DCM would let the base drive on the other wheels");
  }
}

const JointLimits& limits_of(const JointLimitsByName& limits, const DeviceSpec& servo) {
  const auto it = limits.find(servo.role);
  if (it == limits.end())
    throw std::invalid_argument("no joint limits for " + servo.role + " (servo id " +
                                std::to_string(servo.id) + ")");
  return it->second;
}

}  // namespace mavi::dcm
