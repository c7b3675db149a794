# The SLAM filter's parameters (mavi::Mapping's slam_file; the same names as
# `mavi_slam_offline --set name=value`). These are the core library's defaults, measured on the
# Intel and MIT CSAIL logs (README, "Mapping"); an unknown name is an error.
resolution: 0.05
particles: 30
linear_update: 0.2
angular_update: 0.2
# The motion input: the wheel odometry corrected by matching each scan to the scans just before
# it (laser_odometry.hpp); false: the wheel odometry alone.
laser_odometry: true
