# The robot description: params/mavi.urdf read with urdfdom into plain data (no DDS). The robot
# state publisher (component/, added with it) publishes it as robot_description and tf.
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mavi_robot_description STATIC src/robot_description.cpp)
target_include_directories(mavi_robot_description PUBLIC include)
target_compile_options(mavi_robot_description PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_robot_description PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model)
target_compile_definitions(mavi_robot_description PUBLIC
  MAVI_ROBOT_URDF="${CMAKE_SOURCE_DIR}/params/mavi.urdf")

mavi_add_test(robot_description_test SOURCES test/robot_description_test.cpp
  LIBS mavi_robot_description)
