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
# Torque is the DCM's alone (README, "Safety"): on once the bus is up, as `make run` and the robot
# have always driven; false leaves it off until the operator publishes true on dcm/torque. The
# operator's dcm/torque has the last word, also when the bus comes back.
torque_on_start: true
