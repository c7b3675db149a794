# The collision monitor: the last check on every base command. Library (no DDS): the check of a
# command against obstacle points and the footprint, the points the lidar and the ultrasonic
# sensors give, and the laser's mount in the plane. It uses locomotion's twist and command sources'
# table (the commands it checks are locomotion's) and the robot description's mounts.
# component/: mavi::CollisionMonitor (link whole).
add_library(mavi_collision_monitor_core STATIC src/collision_monitor.cpp src/obstacle_sensors.cpp
  src/laser_mount.cpp)
target_include_directories(mavi_collision_monitor_core PUBLIC include)
target_compile_options(mavi_collision_monitor_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_collision_monitor_core PUBLIC mavi_locomotion_core mavi_robot_description)

mavi_add_test(collision_monitor_test SOURCES test/collision_monitor_test.cpp test/obstacle_sensors_test.cpp
  test/laser_mount_test.cpp LIBS mavi_collision_monitor_core)

add_library(mavi_collision_monitor STATIC component/collision_monitor_component.cpp)
target_compile_options(mavi_collision_monitor PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_collision_monitor PUBLIC mavi_collision_monitor_core mavi_runtime mavi_msgs
  PRIVATE mavi_transform_tree)

# On a simulated clock, with mavi::Locomotion behind it as in the launch files.
mavi_add_test(collision_monitor_component_test SOURCES test/collision_monitor_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_collision_monitor>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>")
