#pragma once
// What the software knows of MAVI's arm. Its geometry comes from the robot description
// (params/mavi.urdf): where it is mounted on the base, its links, its joints' names and limits, and
// the grippers' joint limits. params/arm.yaml adds what is not geometry: how fast the controller
// may move each joint, the statics that turn motor currents into forces, and the grippers' finger
// opening. The manipulator and the simulator read the same two files: on the robot they are the
// calibration, in simulation they are also the truth.
//
// From the URDF, the arm is the chain from base_link to the tool frame `tool_link`, eight joints:
//   arm_mount    fixed: the arm frame in base_link (a translation and a turn about z; the lift
//                stands vertical), ArmMount;
//   lift         prismatic along z, at the arm frame's origin (d0);
//   shoulder     revolute about z, l0 above the lift (its origin (0, 0, l0));
//   elbow        revolute about z, l1 along the upper arm (origin (l1, 0, 0));
//   wrist_yaw    revolute about z, l2 along the forearm (origin (l2, 0, 0));
//   wrist_pitch  revolute about −y (positive lifts the tool), l3 on (origin (l3, 0, 0));
//   wrist_roll   revolute about x, the last link, l4 on (origin (l4, 0, 0));
//   tool_joint   fixed: the tool point between the fingertips, l5 on (origin (l5, 0, 0)).
// The names are the URDF's (those above are MAVI's); every origin but the mount's is unrotated, as
// arm_kinematics.hpp assumes. Anything else throws ArmDescriptionError naming the URDF and the
// joint. A gripper of arm.yaml is the URDF joint of its name; its limits are its open and closed
// positions (arm.yaml says which end closes).
//
// arm.yaml is strict: an unknown key, a missing one, a wrong type, a NaN or an inconsistent value
// (a velocity beyond the joint's limit in the URDF) throws ArmDescriptionError naming the file, the
// line and the key.
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "mavi/manipulator/arm_kinematics.hpp"
#include "mavi/manipulator/cartesian_path.hpp"

namespace mavi::robot {
class RobotDescription;
}

namespace mavi::manipulator {

struct ArmDescriptionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The arm frame in base_link: a translation and a turn about z (the lift stands vertical).
struct ArmMount {
  double x = 0.12, y = 0.0, z = 0.10, yaw = 0.0;
};

// Statics of the joints (see arm_statics.hpp).
struct ArmStatics {
  double torque_constant_nm_per_a = 1.5;    // output torque per motor ampere (MX-106 at 12 V)
  double motor_viscous_a_per_rad_s = 0.05;  // the current that turning the output at 1 rad/s takes
  double motor_inertia_a_per_rad_s2 =
      0.004;  // the current that accelerating the output at 1 rad/s² takes
  double lift_lead_m_per_rev = 0.008;
  double lift_efficiency = 0.4;  // of the lead screw, torque to force
  double lifted_mass_kg = 3.0;   // all that the lift carries
  double wrist_mass_kg = 0.6;    // beyond the pitch axis: the roll joint, the gripper
  double wrist_com_m = 0.09;     // its centre of mass from the pitch axis, along the last link
};

// A parallel gripper on one servo: the finger opening is linear in the joint angle.
struct GripperSpec {
  std::string role;              // its joint (the URDF's, the bus layout's role)
  double open_position = 0.0;    // rad: fingers apart by max_width (one of the joint's limits)
  double closed_position = 1.2;  // rad: fingers touching (the other limit)
  double max_width = 0.085;      // m
  // Fingers cannot pass through each other or open past their stops: a joint a little beyond
  // either end still means 0 or max_width.
  double width(double q) const {
    return std::clamp(max_width * (closed_position - q) / (closed_position - open_position), 0.0,
                      max_width);
  }
  double position(double w) const {
    return closed_position - w / max_width * (closed_position - open_position);
  }
  // Virtual work, τ dq = F dw: the squeeze a joint torque makes.
  double metres_per_rad() const { return max_width / std::abs(closed_position - open_position); }
};

struct ArmDescription {
  ArmMount mount;
  ArmGeometry geometry;
  std::array<std::string, 6> joint_names{"lift",      "shoulder",    "elbow",
                                         "wrist_yaw", "wrist_pitch", "wrist_roll"};
  JointLimits limits;
  JointMotionLimits motion;
  ArmStatics statics;
  std::vector<GripperSpec> grippers;
};

// The tool frame the arm's chain ends in.
inline constexpr const char* kToolFrame = "tool_link";

// The arm from the robot description `robot` and the arm file `arm_file` (params/arm.yaml).
ArmDescription load_arm_description(const std::string& arm_file,
                                    const robot::RobotDescription& robot);

}  // namespace mavi::manipulator
