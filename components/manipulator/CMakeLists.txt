# The cylindrical arm. Library (no DDS): analytic IK/FK, the Jacobian, a numeric IK for comparison
# (Eigen, in the .cpp only).
find_path(MAVI_EIGEN_INCLUDE_DIR Eigen/Dense PATH_SUFFIXES eigen3 REQUIRED)
add_library(mavi_manipulator_core STATIC src/arm_kinematics.cpp src/cartesian_path.cpp src/numeric_ik.cpp)
target_include_directories(mavi_manipulator_core PUBLIC include)
target_include_directories(mavi_manipulator_core SYSTEM PRIVATE ${MAVI_EIGEN_INCLUDE_DIR})
target_compile_options(mavi_manipulator_core PRIVATE ${MAVI_WARNINGS})

mavi_add_test(manipulator_test SOURCES test/arm_kinematics_test.cpp test/cartesian_path_test.cpp LIBS mavi_manipulator_core)
