# The small shared pieces (no runtime, no DDS endpoints): the planar pose and twist of the base and
# their group operations, quaternions as Eigen's with yaw helpers, and the conversions of all of
# them, and of time stamps, to and from the geometry_msgs / builtin_interfaces message types.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mavi_geometry STATIC src/pose2d.cpp src/quaternion.cpp src/msg_conversions.cpp
  src/time_conversions.cpp)
target_include_directories(mavi_geometry PUBLIC include)
target_compile_options(mavi_geometry PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_geometry PUBLIC Eigen3::Eigen mavi_msgs)

mavi_add_test(geometry_test SOURCES test/pose2d_test.cpp test/quaternion_test.cpp
  test/msg_conversions_test.cpp test/time_conversions_test.cpp LIBS mavi_geometry)
