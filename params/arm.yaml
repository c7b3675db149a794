# MAVI's cylindrical arm, read by mavi::manipulator::load_arm_description() (strict: every key is
# required, none other is allowed). Lengths in m, angles in rad, joints in the order
# lift d0, θ1 (shoulder), θ2 (elbow), θ3 (wrist yaw), θ4 (wrist pitch), θ5 (wrist roll).
# Plausible for the 1.65 m robot on its 0.42 m base: the lift carries the arm's plane from
# 0.55 m to 1.15 m above the floor, and the arm reaches 0.77 m from the lift.

# The arm frame in base_link: the lift's foot, 0.12 m ahead of the base's centre, 0.10 m up.
mount: {x: 0.12, y: 0.0, z: 0.10, yaw: 0.0}

# l0: the arm's plane above the arm frame with the lift at 0; l1, l2: upper arm and forearm;
# l3: wrist yaw to wrist pitch; l4 + l5: wrist pitch to the tool point (between the fingertips).
geometry: {l0: 0.45, l1: 0.30, l2: 0.25, l3: 0.10, l4: 0.10, l5: 0.12}

joints:
  names: [lift, shoulder, elbow, wrist_yaw, wrist_pitch, wrist_roll]  # the bus layout's roles
  lower: [0.0, -2.5, -2.6, -2.6, -1.6, -3.1]   # as params/robot_bus.yaml
  upper: [0.6, 2.5, 2.6, 2.6, 1.6, 3.1]
  # Below the servos' ceilings (robot_bus.yaml), for smooth moves near a person.
  max_velocity: [0.007, 1.0, 1.0, 1.5, 1.5, 2.0]
  max_acceleration: [0.02, 2.0, 2.0, 3.0, 3.0, 4.0]

# How motor currents turn into forces (arm_statics.hpp). The MX-106 at 12 V: 8.0 N·m stall torque
# at 5.2 A, so about 1.5 N·m per A at the output; the gear train's friction as a viscous current,
# and the rotor's inertia as the current that accelerating it takes (both at the output shaft).
statics:
  torque_constant_nm_per_a: 1.5
  motor_viscous_a_per_rad_s: 0.05
  motor_inertia_a_per_rad_s2: 0.004
  lift_lead_m_per_rev: 0.008   # as the bus layout's lead_m_per_rev
  lift_efficiency: 0.4         # a trapezoidal lead screw
  lifted_mass_kg: 3.0
  wrist_mass_kg: 0.6
  wrist_com_m: 0.09

# Parallel grippers: the finger opening from the joint angle (robot_bus.yaml gives 0 to 1.2 rad).
grippers:
  gripper: {open_position: 0.0, closed_position: 1.2, max_width: 0.085}
  base_gripper: {open_position: 0.0, closed_position: 1.2, max_width: 0.06}
