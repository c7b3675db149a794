# MAVI's Dynamixel bus: every device by ID (the paper's layout). Joint values in SI units: rad,
# or m for the lift. direction -1: mounted mirrored. offset: joint value at encoder zero.
# gear_ratio: motor turns per output turn. Checked strictly by mavi::dcm::load_bus_layout().
baud: 1000000
# The Mecanum base: wheel radius and half the wheelbase (lx) and half the track (ly), in m.
base: {wheel_radius: 0.076, lx: 0.225, ly: 0.215}
devices:
  # Mecanum base: MX-106(2.0) in velocity mode; the right-hand motors face the other way.
  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: velocity, direction: 1, max_velocity: 5.0}
  - {id: 2, model: MX-106(2.0), role: front_right_wheel, mode: velocity, direction: -1, max_velocity: 5.0}
  - {id: 3, model: MX-106(2.0), role: rear_left_wheel, mode: velocity, direction: 1, max_velocity: 5.0}
  - {id: 4, model: MX-106(2.0), role: rear_right_wheel, mode: velocity, direction: -1, max_velocity: 5.0}
  # Cylindrical arm: the vertical lift d0 on an 8 mm lead screw (multi-turn), three planar joints,
  # wrist pitch and roll, and the parallel gripper. All in current-based position mode: the Goal
  # Current caps each joint's torque, so the arm yields to what it runs into (compliance) and the
  # grippers squeeze with a chosen force; max_current is the hard Current Limit behind it.
  # The lift's speed is the servo's: an MX-106 turns at most about 55 rpm at 12 V without load,
  # so 8 mm per turn gives 7 mm/s (the full 0.6 m in about 90 s).
  - {id: 5, model: MX-106(2.0), role: lift, mode: current_based_position, lead_m_per_rev: 0.008, min: 0.0, max: 0.60, max_velocity: 0.007, max_current: 4.0}
  - {id: 6, model: MX-106(2.0), role: shoulder, mode: current_based_position, offset: -3.14159, min: -2.5, max: 2.5, max_velocity: 2.0, max_current: 4.0}
  - {id: 7, model: MX-106(2.0), role: elbow, mode: current_based_position, offset: -3.14159, min: -2.6, max: 2.6, max_velocity: 2.0, max_current: 4.0}
  - {id: 8, model: MX-106(2.0), role: wrist_yaw, mode: current_based_position, offset: -3.14159, min: -2.6, max: 2.6, max_velocity: 3.0, max_current: 4.0}
  - {id: 9, model: MX-106(2.0), role: wrist_pitch, mode: current_based_position, offset: -3.14159, min: -1.6, max: 1.6, max_velocity: 3.0, max_current: 4.0}
  - {id: 10, model: MX-106(2.0), role: wrist_roll, mode: current_based_position, offset: -3.14159, min: -3.1, max: 3.1, max_velocity: 4.0, max_current: 4.0}
  - {id: 11, model: MX-106(2.0), role: gripper, mode: current_based_position, offset: -3.14159, min: 0.0, max: 1.2, max_velocity: 3.0, max_current: 2.0}
  - {id: 12, model: MX-106(2.0), role: base_gripper, mode: current_based_position, offset: -3.14159, min: 0.0, max: 1.2, max_velocity: 3.0, max_current: 2.0}
  # Pan-tilt-roll head following the HMD.
  - {id: 13, model: MX-106(2.0), role: ptru_pan, mode: position, offset: -3.14159, min: -2.8, max: 2.8, max_velocity: 5.0}
  - {id: 14, model: MX-106(2.0), role: ptru_tilt, mode: position, offset: -3.14159, min: -0.8, max: 0.8, max_velocity: 5.0}
  - {id: 15, model: MX-106(2.0), role: ptru_roll, mode: position, offset: -3.14159, min: -0.5, max: 0.5, max_velocity: 5.0}
  # Sensor modules (components/dcm/SENSOR_MODULES.md).
  - {id: 20, model: MAVI-IMU, role: body_imu}
  - {id: 21, model: MAVI-IMU, role: head_imu}
  - {id: 50, model: MAVI-FORCE, role: force_sensing}
  # Twelve ultrasonic range finders, every 30° around the base, 0 = straight ahead, counter-clockwise.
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
