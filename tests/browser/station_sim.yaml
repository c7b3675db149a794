# The browser tests' launch (harness.mjs fills in the @...@ values): params/sim.yaml's robot and
# stack (the simulated MAVI in params/worlds/flat.yaml, the DCM on its line, lidar, SLAM,
# navigation, collision monitor, locomotion, manipulator, PTRU), and on the client the headset view
# and mavi::OperatorStation, with what a test must have its own: pty links under the run's folder,
# a free port and a fixed token, the cameras' size and rate, an object of 4 cm in the gripper (for
# the grasp), no snapshots, status lines or demo talkers.
domain: 0   # the harness passes --domain (one per test file)
clock: system
discovery:
  mode: multicast
hosts:
  robot:
    processes:
      robot_main:
        threads:
          dcm: {realtime_priority: 80}
        components:
          - type: mavi::Simulator
            name: sim
            parameters: {bus_file: robot_bus.yaml, link: "@DIR@/bus", lidar_link: "@DIR@/lidar", realtime_priority: 85,
                         world: worlds/flat.yaml, snapshot_period_s: 0.0, status_period_s: 0.0, seed: 19,
                         camera_model: fisheye, camera_fov: 3.2, camera_rate_hz: @CAMERA_RATE@,
                         camera_width: @CAMERA_WIDTH@, camera_height: @CAMERA_HEIGHT@, gripper_objects: [0.04, 0.0]}
          - type: mavi::Dcm
            name: dcm
            param_file: "@PARAMS@/dcm.yaml"
            parameters: {port: "@DIR@/bus"}
            thread: dcm
          - type: mavi::Lidar
            name: lidar
            parameters: {port: "@DIR@/lidar"}
          - type: mavi::RobotStatePublisher
            name: robot_state_publisher
          - type: mavi::CollisionMonitor
            name: collision_monitor
            thread: dcm
          - type: mavi::Locomotion
            name: locomotion
            thread: dcm
          - type: mavi::Manipulator
            name: manipulator
            thread: dcm
          - type: mavi::Ptru
            name: ptru
            thread: dcm
          - type: mavi::Mapping
            name: mapping
            parameters: {initial_pose: [1.0, 7.25, 0.0], slam_file: slam_sim.yaml}
          - type: mavi::Navigator
            name: navigator
  client:
    processes:
      client_main:
        standalone: true
        components:
          - type: mavi::HeadsetView
            name: headset
            parameters: {view_width: @VIEW_WIDTH@, view_height: @VIEW_HEIGHT@, rate_hz: @VIEW_RATE@,
                         publish_downlink_latency: false}
          - type: mavi::OperatorStation
            name: station
            parameters: {address: 127.0.0.1, port: @PORT@, token: "@TOKEN@", web_root: "@WEB_ROOT@"}
