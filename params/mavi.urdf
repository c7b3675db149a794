<?xml version="1.0"?>
<!-- MAVI's robot description: the one place for the robot's geometry, joints, limits, sensor
     mounts and footprint. Read by mavi::robot::RobotDescription (components/robot), published as
     robot_description and tf by mavi::RobotStatePublisher; the simulator builds its body from it.
     Frames as REP 103/105: base_link at the floor under the base's centre, x forward, y left, z up;
     optical frames z forward, x right, y down. Lengths in m, angles in rad, velocities in rad/s
     (m/s for the lift), efforts in N·m (N for the lift).
     The footprint is base_link's collision box, seen from above. -->
<robot name="mavi">
  <!-- The base: 0.66 m × 0.60 m, 0.30 m high (the simulated body's). -->
  <link name="base_link">
    <visual><origin xyz="0 0 0.19"/><geometry><box size="0.66 0.60 0.22"/></geometry></visual>
    <collision><origin xyz="0 0 0.19"/><geometry><box size="0.66 0.60 0.22"/></geometry></collision>
  </link>

  <!-- Four Mecanum wheels, radius 0.076 m, at (±lx, ±ly) = (±0.225, ±0.215) m. Positive velocity
       rolls the robot forward (axis +y). The velocity limit is the MX-106's in velocity mode. -->
  <link name="front_left_wheel_link">
    <collision><origin rpy="1.5707963 0 0"/><geometry><cylinder radius="0.076" length="0.10"/></geometry></collision>
  </link>
  <joint name="front_left_wheel" type="continuous">
    <parent link="base_link"/><child link="front_left_wheel_link"/>
    <origin xyz="0.225 0.215 0.076"/><axis xyz="0 1 0"/>
    <limit velocity="5.0" effort="8.0"/>
  </joint>
  <link name="front_right_wheel_link">
    <collision><origin rpy="1.5707963 0 0"/><geometry><cylinder radius="0.076" length="0.10"/></geometry></collision>
  </link>
  <joint name="front_right_wheel" type="continuous">
    <parent link="base_link"/><child link="front_right_wheel_link"/>
    <origin xyz="0.225 -0.215 0.076"/><axis xyz="0 1 0"/>
    <limit velocity="5.0" effort="8.0"/>
  </joint>
  <link name="rear_left_wheel_link">
    <collision><origin rpy="1.5707963 0 0"/><geometry><cylinder radius="0.076" length="0.10"/></geometry></collision>
  </link>
  <joint name="rear_left_wheel" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel_link"/>
    <origin xyz="-0.225 0.215 0.076"/><axis xyz="0 1 0"/>
    <limit velocity="5.0" effort="8.0"/>
  </joint>
  <link name="rear_right_wheel_link">
    <collision><origin rpy="1.5707963 0 0"/><geometry><cylinder radius="0.076" length="0.10"/></geometry></collision>
  </link>
  <joint name="rear_right_wheel" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel_link"/>
    <origin xyz="-0.225 -0.215 0.076"/><axis xyz="0 1 0"/>
    <limit velocity="5.0" effort="8.0"/>
  </joint>

  <!-- The lidar (RPLIDAR A2), its scan plane 0.30 m above the floor, looking forward. -->
  <link name="laser"/>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/><child link="laser"/><origin xyz="0.15 0 0.30"/>
  </joint>
  <!-- The body IMU (BNO055) at the base's centre. -->
  <link name="body_imu_link"/>
  <joint name="body_imu_joint" type="fixed">
    <parent link="base_link"/><child link="body_imu_link"/><origin xyz="0 0 0.15"/>
  </joint>
  <!-- Twelve ultrasonic range finders, every 30° around the base, 0 straight ahead,
       counter-clockwise, 0.30 m from the centre, each looking outwards along its x. -->
  <link name="ultrasonic_0"/>
  <joint name="ultrasonic_0_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_0"/>
    <origin xyz="0.300000 0.000000 0.20" rpy="0 0 0.0000000"/>
  </joint>
  <link name="ultrasonic_1"/>
  <joint name="ultrasonic_1_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_1"/>
    <origin xyz="0.259808 0.150000 0.20" rpy="0 0 0.5235988"/>
  </joint>
  <link name="ultrasonic_2"/>
  <joint name="ultrasonic_2_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_2"/>
    <origin xyz="0.150000 0.259808 0.20" rpy="0 0 1.0471976"/>
  </joint>
  <link name="ultrasonic_3"/>
  <joint name="ultrasonic_3_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_3"/>
    <origin xyz="0.000000 0.300000 0.20" rpy="0 0 1.5707963"/>
  </joint>
  <link name="ultrasonic_4"/>
  <joint name="ultrasonic_4_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_4"/>
    <origin xyz="-0.150000 0.259808 0.20" rpy="0 0 2.0943951"/>
  </joint>
  <link name="ultrasonic_5"/>
  <joint name="ultrasonic_5_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_5"/>
    <origin xyz="-0.259808 0.150000 0.20" rpy="0 0 2.6179939"/>
  </joint>
  <link name="ultrasonic_6"/>
  <joint name="ultrasonic_6_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_6"/>
    <origin xyz="-0.300000 0.000000 0.20" rpy="0 0 3.1415927"/>
  </joint>
  <link name="ultrasonic_7"/>
  <joint name="ultrasonic_7_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_7"/>
    <origin xyz="-0.259808 -0.150000 0.20" rpy="0 0 3.6651914"/>
  </joint>
  <link name="ultrasonic_8"/>
  <joint name="ultrasonic_8_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_8"/>
    <origin xyz="-0.150000 -0.259808 0.20" rpy="0 0 4.1887902"/>
  </joint>
  <link name="ultrasonic_9"/>
  <joint name="ultrasonic_9_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_9"/>
    <origin xyz="-0.000000 -0.300000 0.20" rpy="0 0 4.7123890"/>
  </joint>
  <link name="ultrasonic_10"/>
  <joint name="ultrasonic_10_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_10"/>
    <origin xyz="0.150000 -0.259808 0.20" rpy="0 0 5.2359878"/>
  </joint>
  <link name="ultrasonic_11"/>
  <joint name="ultrasonic_11_joint" type="fixed">
    <parent link="base_link"/><child link="ultrasonic_11"/>
    <origin xyz="0.259808 -0.150000 0.20" rpy="0 0 5.7595865"/>
  </joint>

  <!-- The cylindrical arm (components/manipulator/include/mavi/manipulator/arm_kinematics.hpp):
       its frame, arm_base_link, at the lift's foot 0.12 m ahead of the base's centre, 0.10 m up;
       the lift d0 along z; the arm's plane l0 = 0.45 m above the lift's foot; θ1, θ2, θ3 about z
       with links l1 = 0.30, l2 = 0.25, l3 = 0.10 m; the wrist's pitch θ4 about the horizontal axis
       across the heading (positive lifts the tool: about −y); the roll θ5 about the last link,
       l4 = 0.10 m from the pitch axis; the tool point, between the fingertips, l5 = 0.12 m beyond.
       Limits and velocities are the servos' (the manipulator moves slower: params/arm.yaml). -->
  <link name="arm_base_link"/>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/><child link="arm_base_link"/><origin xyz="0.12 0 0.10"/>
  </joint>
  <link name="lift_link"/>
  <joint name="lift" type="prismatic">
    <parent link="arm_base_link"/><child link="lift_link"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <!-- an 8 mm lead screw at 40 % efficiency: 8 N·m give about 2500 N -->
    <limit lower="0.0" upper="0.60" velocity="0.007" effort="2500"/>
  </joint>
  <link name="upper_arm_link"/>
  <joint name="shoulder" type="revolute">
    <parent link="lift_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.45"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="2.0" effort="8.0"/>
  </joint>
  <link name="forearm_link"/>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0.30 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="2.0" effort="8.0"/>
  </joint>
  <link name="wrist_yaw_link"/>
  <joint name="wrist_yaw" type="revolute">
    <parent link="forearm_link"/><child link="wrist_yaw_link"/>
    <origin xyz="0.25 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="3.0" effort="8.0"/>
  </joint>
  <link name="wrist_pitch_link"/>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_yaw_link"/><child link="wrist_pitch_link"/>
    <origin xyz="0.10 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-1.6" upper="1.6" velocity="3.0" effort="8.0"/>
  </joint>
  <link name="wrist_roll_link"/>
  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_pitch_link"/><child link="wrist_roll_link"/>
    <origin xyz="0.10 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" velocity="4.0" effort="8.0"/>
  </joint>
  <link name="tool_link"/>
  <joint name="tool_joint" type="fixed">
    <parent link="wrist_roll_link"/><child link="tool_link"/><origin xyz="0.12 0 0"/>
  </joint>
  <!-- The parallel gripper: its servo's angle, 0 open (0.085 m between the fingers) to 1.2 closed. -->
  <link name="gripper_link"/>
  <joint name="gripper" type="revolute">
    <parent link="wrist_roll_link"/><child link="gripper_link"/>
    <origin xyz="0.05 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0.0" upper="1.2" velocity="3.0" effort="8.0"/>
  </joint>
  <!-- The small gripper on the base, front left: 0 open (0.06 m) to 1.2 closed. -->
  <link name="base_gripper_link"/>
  <joint name="base_gripper" type="revolute">
    <parent link="base_link"/><child link="base_gripper_link"/>
    <origin xyz="0.30 0.18 0.25"/><axis xyz="1 0 0"/>
    <limit lower="0.0" upper="1.2" velocity="3.0" effort="8.0"/>
  </joint>

  <!-- The PTRU (components/ptru/include/mavi/ptru/head_mapping.hpp): pan about z, tilt about the
       panned y (positive looks down), roll about the tilted x, all through one point 1.30 m above
       the floor, 0.05 m ahead of the centre. On the head: the head IMU and the fisheye stereo
       pair, 0.06 m apart (left at +y), each with its optical frame. -->
  <link name="ptru_pan_link"/>
  <joint name="ptru_pan" type="revolute">
    <parent link="base_link"/><child link="ptru_pan_link"/>
    <origin xyz="0.05 0 1.30"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="5.0" effort="8.0"/>
  </joint>
  <link name="ptru_tilt_link"/>
  <joint name="ptru_tilt" type="revolute">
    <parent link="ptru_pan_link"/><child link="ptru_tilt_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" velocity="5.0" effort="8.0"/>
  </joint>
  <link name="head_link"/>
  <joint name="ptru_roll" type="revolute">
    <parent link="ptru_tilt_link"/><child link="head_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" velocity="5.0" effort="8.0"/>
  </joint>
  <link name="head_imu_link"/>
  <joint name="head_imu_joint" type="fixed">
    <parent link="head_link"/><child link="head_imu_link"/><origin xyz="-0.03 0 0.04"/>
  </joint>
  <link name="stereo_left"/>
  <joint name="stereo_left_joint" type="fixed">
    <parent link="head_link"/><child link="stereo_left"/><origin xyz="0 0.03 0"/>
  </joint>
  <link name="stereo_left_optical"/>
  <joint name="stereo_left_optical_joint" type="fixed">
    <parent link="stereo_left"/><child link="stereo_left_optical"/>
    <origin rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="stereo_right"/>
  <joint name="stereo_right_joint" type="fixed">
    <parent link="head_link"/><child link="stereo_right"/><origin xyz="0 -0.03 0"/>
  </joint>
  <link name="stereo_right_optical"/>
  <joint name="stereo_right_optical_joint" type="fixed">
    <parent link="stereo_right"/><child link="stereo_right_optical"/>
    <origin rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
