#pragma once
// The limits the DCM holds each servo's joint to, from the robot description (params/mavi.urdf):
// the bus layout says which joint a servo drives and how its raw units map to it; the description
// says how far and how fast that joint may go. Both are read at start, and checked against each
// other here, before anything reaches a servo.
//
// Every servo's joint must be a joint of the description; a linear servo (lead_m_per_rev) must
// drive a prismatic joint and a rotary one a revolute or continuous joint; a servo in a position
// mode needs its joint's position limits (a continuous joint has none); a velocity limit must be
// within what the MX-106 can turn through the servo's gear (Velocity Limit 1023 × 0.229 rpm at the
// motor: a limit beyond it would be silently capped by the servo). Errors (BusLayoutError) name
// the bus layout file, the robot description file, the servo and the joint.
//
// The DCM alone keeps the base from driving on three wheels (bus_cycle.hpp, wheels_driven()), and
// it counts as wheels only the velocity-mode servos of its layout; locomotion commands the four
// wheels the description names. So a layout must drive each of those four with a velocity-mode
// servo (require_wheel_servos()), or a wheel left out of it would never hold the others still.
#include <map>
#include <optional>
#include <string>

#include "mavi/dcm/bus_layout.hpp"

namespace mavi::robot {
class RobotDescription;
}

namespace mavi::dcm {

struct JointLimits {
  std::optional<double> lower, upper;  // rad, or m for a linear joint; none: a continuous joint
  double velocity = 0;                 // rad/s or m/s; 0: the servo's own ceiling
};

// By joint name (a servo's role).
using JointLimitsByName = std::map<std::string, JointLimits>;

// The limits of the joint of every servo in `layout`, from `robot`, checked as above.
JointLimitsByName joint_limits(const BusLayout& layout, const robot::RobotDescription& robot);

// Every wheel joint of `robot`'s Mecanum base (wheel_base().joints) is a velocity-mode servo of
// `layout`; else throws BusLayoutError naming the wheel, the bus layout file and the robot
// description file. A description without a Mecanum base has no wheel to check.
void require_wheel_servos(const BusLayout& layout, const robot::RobotDescription& robot);

// The limits of `servo`'s joint in `limits`; throws std::invalid_argument naming it if there are
// none (a table not made by joint_limits() for this layout).
const JointLimits& limits_of(const JointLimitsByName& limits, const DeviceSpec& servo);

}  // namespace mavi::dcm
