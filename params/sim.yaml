# The main job of `make run`: the simulated MAVI and the robot's stack on it.
#  - sim plays every device of params/robot_bus.yaml on a simulated serial line at /tmp/mavi_bus (a
#    Unix socket the DCM opens as it would a tty: see the README's simulator section) and moves the
#    simulated MAVI in the flat of params/worlds/flat.yaml as its wheel servos turn (and loads the
#    arm's servos with gravity and pushes); the DCM drives the bus at 100 Hz exactly as it would
#    drive the robot's USB-TTL adapter (each in a thread of its own: the DCM's cycle must not wait
#    for other callbacks);
#  - the lidar driver reads the simulated RPLIDAR on /tmp/mavi_lidar (the mapping builds the map
#    from it and the odometry); the robot state publisher puts params/mavi.urdf on tf (with the
#    mapping's and the locomotion's: map -> odom -> base_link -> every sensor and link); the
#    collision monitor checks every cmd_vel against the scan and the ultrasonic sensors, and the
#    locomotion controller turns the checked commands into wheel goals for the DCM and publishes
#    odom; the manipulator takes pose, joint and twist goals for the arm and commands for the
#    grippers; the PTRU points the head where the client's HMD will be when the picture is shown;
#  - talker -> listener on `chatter`: both in the robot's process, zero-copy in-process;
#  - talker_dds (robot) -> listener_dds (client) on `chatter_dds`: the client's process is
#    standalone, so even this all-in-one launch starts it as a second OS process and the messages
#    cross Fast DDS; so do the stereo pictures to the client's headset view (mavi::HeadsetView);
#  - the operator's station (mavi::OperatorStation) on the client: the web page at the URL it prints.
# Run one host's share with --host robot / --host client (on two machines, for instance).
domain: 0
clock: system   # stamps comparable across hosts (chrony); the HMD and the cameras are timed by it
discovery:
  mode: multicast
qos:
  chatter_dds: {depth: 20}
hosts:
  robot:
    processes:
      robot_main:
        threads:
          # The DCM's 100 Hz cycle runs real-time, as on the robot (without the privilege this
          # degrades to a warning); the simulated devices serve above it, as their own processors would.
          dcm: {realtime_priority: 80}
        components:
          - type: mavi::Simulator
            name: sim
            # MAVI's stereo head has fisheye lenses: they cover the headset's view however it turns.
            parameters: {bus_file: robot_bus.yaml, link: /tmp/mavi_bus, realtime_priority: 85, world: worlds/flat.yaml,
                         snapshot_path: /tmp/mavi_sim.png, snapshot_period_s: 5.0, camera_model: fisheye, camera_fov: 3.2}
          - type: mavi::Dcm
            name: dcm
            param_file: dcm.yaml
            thread: dcm
          - type: mavi::Lidar
            name: lidar
            parameters: {port: /tmp/mavi_lidar}
          # The robot description (params/mavi.urdf) on tf: every fixed frame (the lidar's, the
          # sensors', the cameras') on tf_static, the joints of joint_states on tf, the URDF on
          # robot_description.
          - type: mavi::RobotStatePublisher
            name: robot_state_publisher
          # Drive it: build/bin/mavi_drive --vx 0.3 --seconds 3 (from another terminal). Every
          # command passes the collision monitor (cmd_vel -> cmd_vel_checked/<source>); locomotion
          # takes nothing else, so without the monitor the base stands still.
          - type: mavi::CollisionMonitor
            name: collision_monitor
            thread: dcm
          - type: mavi::Locomotion
            name: locomotion
            thread: dcm
          # Move the arm: build/bin/mavi_arm pose 0.55 -0.25 0.75 (from another terminal).
          - type: mavi::Manipulator
            name: manipulator
            thread: dcm
          # Turn the head: build/bin/mavi_head --pan-deg 40 --tilt-deg 10 (the client's HMD).
          - type: mavi::Ptru
            name: ptru
            thread: dcm
          # Laser SLAM on the scans and the odometry; its filter runs on a thread of its own.
          # Save the map: publish a YAML path on map/save (or set save_map_on_exit).
          - type: mavi::Mapping
            name: mapping
            parameters: {initial_pose: [1.0, 7.25, 0.0], slam_file: slam_sim.yaml}   # the simulator's start_pose: map = its world
          # Goes where goal_pose says (in map): OMPL plans on the mapping's map, the path is followed,
          # new obstacles on it make it plan again; the collision monitor has the last word.
          - type: mavi::Navigator
            name: navigator
          - type: mavi::Talker
            name: talker
            param_file: talker.yaml
          - type: mavi::Listener
            name: listener
          - type: mavi::Talker
            name: talker_dds
            param_file: talker.yaml
            parameters: {topic: chatter_dds, prefix: "over DDS"}
  client:
    processes:
      client_main:
        standalone: true
        components:
          - type: mavi::Listener
            name: listener_dds
            parameters: {topic: chatter_dds}
          # The HMD's eye views, re-projected to the head's orientation at display. The downlink
          # latency the PTRU's prediction adds is the station's (capture to paint, measured in the
          # driver's page), not this estimate: one publisher of headset/downlink_latency.
          - type: mavi::HeadsetView
            name: headset
            parameters: {publish_downlink_latency: false}
          # The operator's station: open the URL it prints (http://127.0.0.1:8080/?token=...) to
          # watch, drive, navigate, move the arm and turn the head. On a thread of its own (no
          # `thread:`), its networking on one more; the web page from components/station/web.
          - type: mavi::OperatorStation
            name: station
