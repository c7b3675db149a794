# The cylindrical arm. Library (no DDS): analytic IK/FK, the Jacobian, a numeric IK for comparison,
# Cartesian and joint paths, the statics (currents to the tool's wrench), the tool frame, the
# grippers' logic and the 100 Hz arm controller; Eigen in the .cpp files, and Eigen's quaternion in
# tool_frame.hpp. The arm's geometry comes from the robot description (mavi_robot_description),
# the rest from params/arm.yaml.
# component/: mavi::Manipulator (link whole).
find_path(MAVI_EIGEN_INCLUDE_DIR Eigen/Dense PATH_SUFFIXES eigen3 REQUIRED)
add_library(mavi_manipulator_core STATIC src/arm_kinematics.cpp src/cartesian_path.cpp src/numeric_ik.cpp
  src/arm_description.cpp src/arm_statics.cpp src/tool_frame.cpp src/gripper_control.cpp src/arm_controller.cpp)
target_include_directories(mavi_manipulator_core PUBLIC include)
target_include_directories(mavi_manipulator_core SYSTEM PUBLIC ${MAVI_EIGEN_INCLUDE_DIR})
target_compile_options(mavi_manipulator_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_manipulator_core PRIVATE yaml-cpp mavi_robot_description)

mavi_add_test(manipulator_test SOURCES test/arm_kinematics_test.cpp test/cartesian_path_test.cpp test/arm_statics_test.cpp
  test/tool_frame_test.cpp test/gripper_control_test.cpp test/arm_controller_test.cpp test/arm_description_test.cpp
  LIBS mavi_manipulator_core mavi_robot_description)
target_compile_definitions(manipulator_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_library(mavi_manipulator STATIC component/manipulator_component.cpp)
target_compile_options(mavi_manipulator PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_manipulator PUBLIC mavi_manipulator_core mavi_dcm_protocol mavi_runtime mavi_msgs
  PRIVATE mavi_robot_description)

mavi_add_test(manipulator_component_test SOURCES test/manipulator_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_manipulator>")
