# MAVI on the real robot: the robot host runs the drivers and the control layer; the client
# drives it over the network (build/bin/mavi_drive, or any cmd_vel publisher on the same domain),
# moves the arm (build/bin/mavi_arm), streams the HMD's orientation on hmd/orientation and shows
# the headset's views (mavi::HeadsetView, from the JPEG pictures).
#   robot:  build/bin/mavi_bringup params/robot.yaml --host robot
#   client: build/bin/mavi_bringup params/robot.yaml --host client
# The hosts' clocks must agree (chrony or PTP): the head's prediction reads the HMD samples' age.
# Ports: the Dynamixel bus's USB-TTL adapter and the lidar's USB adapter (udev rules giving them
# stable names, e.g. /dev/mavi_bus and /dev/mavi_lidar, are better than ttyUSB numbers).
domain: 0
clock: system   # stamps comparable across hosts (chrony); the HMD and the cameras are timed by it
discovery:
  mode: multicast   # over WiFi: {mode: static_peers, peers: [<client ip>]} or a discovery server
hosts:
  robot:
    processes:
      robot_main:
        threads:
          control: {realtime_priority: 80, lock_memory: true}
        components:
          - type: mavi::Dcm
            name: dcm
            param_file: dcm.yaml
            parameters: {port: /dev/ttyUSB0, reply_timeout_us: 2500}
            thread: control
          # Every base command passes the collision monitor first (locomotion takes nothing else).
          - type: mavi::CollisionMonitor
            name: collision_monitor
            thread: control
          - type: mavi::Locomotion
            name: locomotion
            thread: control
          - type: mavi::Manipulator
            name: manipulator
            thread: control
          - type: mavi::Ptru
            name: ptru
            thread: control
          - type: mavi::Lidar
            name: lidar
            parameters: {port: /dev/ttyUSB1}
          # params/mavi.urdf on tf: the fixed frames on tf_static, the joints on tf.
          - type: mavi::RobotStatePublisher
            name: robot_state_publisher
          - type: mavi::StereoCamera
            name: stereo
            parameters: {left: "0", right: "", rate_hz: 30.0, fisheye: true, horizontal_fov: 3.2}
  client:
    processes:
      client_main:
        components:
          - type: mavi::HeadsetView
            name: headset
            parameters: {compressed: true, publish_downlink_latency: false}   # the station measures it at the page
          # The operator's station: open the URL it prints on the client host's browser. It listens
          # on 127.0.0.1 only; to reach it from another machine set `address` (and keep the token
          # secret: anyone with the URL drives). Its raw-camera streams show nothing here: the
          # camera sends only JPEG to the client; the headset views are what the operator sees.
          - type: mavi::OperatorStation
            name: station
