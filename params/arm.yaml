# MAVI's cylindrical arm: what is not geometry. Read with the robot description by
# mavi::manipulator::load_arm_description() (strict: every key is required, none other is allowed).
# The geometry is params/mavi.urdf's: the mount (joint arm_mount), the links l0..l5 (the origins of
# shoulder, elbow, wrist_yaw, wrist_pitch, wrist_roll and tool_joint), the joints and their limits,
# the grippers' limits. Joints in the chain's order: lift d0, θ1 (shoulder), θ2 (elbow), θ3 (wrist
# yaw), θ4 (wrist pitch), θ5 (wrist roll); m, rad, s.

joints:
  # The controller's limits, below the joints' own (the servos' ceilings, the URDF's velocity
  # limits), for smooth moves near a person.
  max_velocity: [0.007, 1.0, 1.0, 1.5, 1.5, 2.0]
  max_acceleration: [0.02, 2.0, 2.0, 3.0, 3.0, 4.0]

# How motor currents turn into forces (arm_statics.hpp). The MX-106 at 12 V: 8.0 N·m stall torque
# at 5.2 A, so about 1.5 N·m per A at the output; the gear train's friction as a viscous current,
# and the rotor's inertia as the current that accelerating it takes (both at the output shaft).
statics:
  torque_constant_nm_per_a: 1.5
  motor_viscous_a_per_rad_s: 0.05
  motor_inertia_a_per_rad_s2: 0.004
  lift_lead_m_per_rev: 0.008   # as the bus layout's lead_m_per_rev (the manipulator checks it)
  lift_efficiency: 0.4         # a trapezoidal lead screw
  lifted_mass_kg: 3.0
  wrist_mass_kg: 0.6
  wrist_com_m: 0.09

# Parallel grippers, by joint: the finger opening is linear in the joint angle between the joint's
# limits (mavi.urdf: 0 to 1.2 rad); closed_at names the limit where the fingers touch, and at the
# other they are max_width apart.
grippers:
  gripper: {closed_at: upper, max_width: 0.085}
  base_gripper: {closed_at: upper, max_width: 0.06}
