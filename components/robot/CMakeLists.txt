# The robot description: params/mavi.urdf read with urdfdom into plain data (no DDS), and the
# transforms the state publisher derives from it (frame_transforms.hpp). mavi_transform_tree: a tf
# tree of frames (Eigen only), for whoever composes mounts out of tf_static.
# component/: mavi::RobotStatePublisher (link whole).
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mavi_robot_description STATIC src/robot_description.cpp src/frame_transforms.cpp)
target_include_directories(mavi_robot_description PUBLIC include)
target_compile_options(mavi_robot_description PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_robot_description PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model)
target_compile_definitions(mavi_robot_description PUBLIC
  MAVI_ROBOT_URDF="${CMAKE_SOURCE_DIR}/params/mavi.urdf")

add_library(mavi_transform_tree STATIC src/transform_tree.cpp)
target_include_directories(mavi_transform_tree PUBLIC include)
target_compile_options(mavi_transform_tree PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_transform_tree PUBLIC Eigen3::Eigen)

mavi_add_test(robot_description_test SOURCES test/robot_description_test.cpp
  test/frame_transforms_test.cpp test/transform_tree_test.cpp
  LIBS mavi_robot_description mavi_transform_tree)

add_library(mavi_robot_state_publisher STATIC component/robot_state_publisher.cpp)
target_compile_options(mavi_robot_state_publisher PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_robot_state_publisher PUBLIC mavi_robot_description mavi_runtime mavi_msgs)

mavi_add_test(robot_state_publisher_test SOURCES test/robot_state_publisher_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_robot_state_publisher>" mavi_transform_tree)
