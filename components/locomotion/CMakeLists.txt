# Holonomic locomotion. Library (no DDS): Mecanum kinematics, odometry, the command mux, the
# velocity limiter and the yaw-rate fusion. component/: mavi::Locomotion (link whole).
add_library(mavi_locomotion_core STATIC src/mecanum_kinematics.cpp src/odometry.cpp src/command_mux.cpp
  src/velocity_limiter.cpp src/yaw_fusion.cpp)
target_include_directories(mavi_locomotion_core PUBLIC include)
target_compile_options(mavi_locomotion_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_locomotion_core PUBLIC mavi_geometry)

mavi_add_test(locomotion_test SOURCES test/kinematics_test.cpp test/odometry_test.cpp test/command_test.cpp
  LIBS mavi_locomotion_core)

add_library(mavi_locomotion STATIC component/locomotion_component.cpp)
target_compile_options(mavi_locomotion PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_locomotion PUBLIC mavi_locomotion_core mavi_motion_control mavi_dcm_protocol mavi_runtime mavi_msgs)

mavi_add_test(locomotion_component_test SOURCES test/locomotion_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>")
