# Holonomic locomotion. Library (no DDS): Mecanum kinematics, odometry, the command mux and the
# command sources' table (params/command_sources.yaml), the velocity limiter and the yaw-rate
# fusion. component/: mavi::Locomotion (link whole), which takes its wheels from the robot
# description and its commands from the collision monitor (components/collision_monitor).
add_library(mavi_locomotion_core STATIC src/mecanum_kinematics.cpp src/odometry.cpp src/command_mux.cpp
  src/command_sources.cpp src/velocity_limiter.cpp src/yaw_fusion.cpp)
target_include_directories(mavi_locomotion_core PUBLIC include)
target_compile_options(mavi_locomotion_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_locomotion_core PUBLIC mavi_geometry PRIVATE yaml-cpp)

mavi_add_test(locomotion_test SOURCES test/kinematics_test.cpp test/odometry_test.cpp test/command_test.cpp
  test/command_sources_test.cpp LIBS mavi_locomotion_core)
target_compile_definitions(locomotion_test PRIVATE
  MAVI_COMMAND_SOURCES="${CMAKE_SOURCE_DIR}/params/command_sources.yaml")

add_library(mavi_locomotion STATIC component/locomotion_component.cpp)
target_compile_options(mavi_locomotion PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_locomotion PUBLIC mavi_locomotion_core mavi_robot_description mavi_runtime mavi_msgs)

mavi_add_test(locomotion_component_test SOURCES test/locomotion_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>")
