# MAVI's Dynamixel bus: every device by ID (the paper's layout), and only what belongs to the bus.
# A servo's role is the joint it drives, a joint of the robot description (params/mavi.urdf),
# which holds the joints' limits and the robot's geometry (the DCM checks that every servo's joint
# is there, and takes the limits from it); a sensor module's role says what it measures.
# Joint values in SI units: rad, or m for the lift. direction -1: mounted mirrored. offset: joint
# value at encoder zero. gear_ratio: motor turns per output turn; lead_m_per_rev: a linear joint's
# travel per output turn. max_current: the servo's Current Limit (A).
# Checked strictly by mavi::dcm::load_bus_layout().
baud: 1000000
devices:
  # Mecanum base: MX-106(2.0) in velocity mode; the right-hand motors face the other way.
  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: velocity, direction: 1}
  - {id: 2, model: MX-106(2.0), role: front_right_wheel, mode: velocity, direction: -1}
  - {id: 3, model: MX-106(2.0), role: rear_left_wheel, mode: velocity, direction: 1}
  - {id: 4, model: MX-106(2.0), role: rear_right_wheel, mode: velocity, direction: -1}
  # Cylindrical arm: the vertical lift d0 on an 8 mm lead screw (multi-turn), three planar joints,
  # wrist pitch and roll, and the parallel gripper. All in current-based position mode: the Goal
  # Current caps each joint's torque, so the arm yields to what it runs into (compliance) and the
  # grippers squeeze with a chosen force; max_current is the hard Current Limit behind it.
  # The lift's speed limit (mavi.urdf) is the servo's: an MX-106 turns at most about 55 rpm at 12 V
  # without load, so 8 mm per turn gives 7 mm/s (the full 0.6 m in about 90 s).
  - {id: 5, model: MX-106(2.0), role: lift, mode: current_based_position, lead_m_per_rev: 0.008, max_current: 4.0}
  - {id: 6, model: MX-106(2.0), role: shoulder, mode: current_based_position, offset: -3.14159, max_current: 4.0}
  - {id: 7, model: MX-106(2.0), role: elbow, mode: current_based_position, offset: -3.14159, max_current: 4.0}
  - {id: 8, model: MX-106(2.0), role: wrist_yaw, mode: current_based_position, offset: -3.14159, max_current: 4.0}
  - {id: 9, model: MX-106(2.0), role: wrist_pitch, mode: current_based_position, offset: -3.14159, max_current: 4.0}
  - {id: 10, model: MX-106(2.0), role: wrist_roll, mode: current_based_position, offset: -3.14159, max_current: 4.0}
  - {id: 11, model: MX-106(2.0), role: gripper, mode: current_based_position, offset: -3.14159, max_current: 2.0}
  - {id: 12, model: MX-106(2.0), role: base_gripper, mode: current_based_position, offset: -3.14159, max_current: 2.0}
  # Pan-tilt-roll head following the HMD.
  - {id: 13, model: MX-106(2.0), role: ptru_pan, mode: position, offset: -3.14159}
  - {id: 14, model: MX-106(2.0), role: ptru_tilt, mode: position, offset: -3.14159}
  - {id: 15, model: MX-106(2.0), role: ptru_roll, mode: position, offset: -3.14159}
  # Sensor modules (components/dcm/SENSOR_MODULES.md).
  - {id: 20, model: MAVI-IMU, role: body_imu}
  - {id: 21, model: MAVI-IMU, role: head_imu}
  - {id: 50, model: MAVI-FORCE, role: force_sensing}
  # Twelve ultrasonic range finders; where each sits is its frame ultrasonic_<n> in mavi.urdf.
  - {id: 30, model: MAVI-US, role: ultrasonic_0}
  - {id: 31, model: MAVI-US, role: ultrasonic_1}
  - {id: 32, model: MAVI-US, role: ultrasonic_2}
  - {id: 33, model: MAVI-US, role: ultrasonic_3}
  - {id: 34, model: MAVI-US, role: ultrasonic_4}
  - {id: 35, model: MAVI-US, role: ultrasonic_5}
  - {id: 36, model: MAVI-US, role: ultrasonic_6}
  - {id: 37, model: MAVI-US, role: ultrasonic_7}
  - {id: 38, model: MAVI-US, role: ultrasonic_8}
  - {id: 39, model: MAVI-US, role: ultrasonic_9}
  - {id: 40, model: MAVI-US, role: ultrasonic_10}
  - {id: 41, model: MAVI-US, role: ultrasonic_11}
