# The planner. Libraries (no DDS): the motion control (below; no OMPL: the locomotion links it for
# the collision monitor), and the planning core (OMPL).

# The collision monitor (the last check on every velocity command, used by mavi::Locomotion), the
# obstacle points it sees, and the path follower.
add_library(mavi_motion_control STATIC src/collision_monitor.cpp src/obstacle_sensors.cpp src/path_follower.cpp)
target_include_directories(mavi_motion_control PUBLIC include)
target_compile_options(mavi_motion_control PRIVATE ${MAVI_WARNINGS})
mavi_add_test(motion_control_test SOURCES test/collision_monitor_test.cpp test/path_follower_test.cpp LIBS mavi_motion_control)
