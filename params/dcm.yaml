# mavi::Dcm on the simulated bus (on the robot: port: /dev/ttyUSB0, and reply_timeout_us raised
# by the adapter's latency timer). `build/bin/mavi_bringup --describe mavi::Dcm` lists every key.
bus_file: robot_bus.yaml
urdf_file: mavi.urdf   # the joints' limits: the DCM holds every servo to its joint's
port: /tmp/mavi_bus
rate_hz: 100.0
reply_timeout_us: 1500
return_delay_us: 0
ultrasonic_per_cycle: 3
command_timeout_s: 0.2
torque_on_start: false
