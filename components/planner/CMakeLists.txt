# The planner. Libraries (no DDS): the collision monitor (below; no OMPL: the locomotion links it),
# and the planning core (OMPL).

# The collision monitor: the last check on every velocity command (used by mavi::Locomotion).
add_library(mavi_collision_monitor STATIC src/collision_monitor.cpp src/obstacle_sensors.cpp)
target_include_directories(mavi_collision_monitor PUBLIC include)
target_compile_options(mavi_collision_monitor PRIVATE ${MAVI_WARNINGS})
mavi_add_test(collision_monitor_test SOURCES test/collision_monitor_test.cpp LIBS mavi_collision_monitor)
