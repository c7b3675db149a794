#pragma once
// What the software knows of MAVI's arm, from params/arm.yaml: where it is mounted on the base, its
// links, the bus roles of its joints, their limits, the statics that turn motor currents into
// forces, and the grippers' finger geometry. The manipulator and the simulator read the same file:
// on the robot it is the calibration, in simulation it is also the truth.
//
// Strict: an unknown key, a missing one, a wrong type, a NaN or an inconsistent value (lower ≥
// upper, a limit outside what the bus layout allows is checked by the component) throws
// ArmDescriptionError naming the file, the line and the key.
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "mavi/manipulator/arm_kinematics.hpp"
#include "mavi/manipulator/cartesian_path.hpp"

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
  std::string role;              // its bus role
  double open_position = 0.0;    // rad: fingers apart by max_width
  double closed_position = 1.2;  // rad: fingers touching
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

ArmDescription load_arm_description(const std::string& path);

}  // namespace mavi::manipulator
