# The SLAM filter's parameters in the simulator (params/sim.yaml): slam.yaml's, and a beam without
# a return clears up to the lidar's range. The simulated lidar misses nothing within its 12 m, so no
# return there means free space. Without this, the cells straight ahead along the flat's 20 m
# corridor (its end wall beyond 12 m) stayed unknown, and goals on the corridor's middle line were
# refused as "unknown space". A real lidar also misses dark and shiny surfaces: robot.yaml keeps
# slam.yaml.
resolution: 0.05
particles: 30
linear_update: 0.2
angular_update: 0.2
clear_on_no_return: true
