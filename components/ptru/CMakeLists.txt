# The pan-tilt-roll head. Library (no DDS; quaternions are Eigen's): rotations, the HMD-to-PTRU
# mapping, head-motion prediction, trace replay, re-projection (OpenCV, in its .cpp only), the
# servo-latency estimate. tools/: mavi_head_eval, mavi_bench_reprojection.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mavi_ptru_core STATIC src/rotation.cpp src/head_mapping.cpp src/head_prediction.cpp src/head_trace.cpp
  src/reprojection.cpp src/fixed_point_map.cpp src/fisheye_map.cpp src/pinhole_map.cpp src/latency_estimator.cpp)
target_include_directories(mavi_ptru_core PUBLIC include)
target_compile_options(mavi_ptru_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_ptru_core PUBLIC Eigen3::Eigen PRIVATE mavi_opencv)

# The re-projection as first written by hand (per pixel, double): the tests' and the benchmark's
# yardstick, not part of the library.
add_library(mavi_ptru_reprojection_reference STATIC tools/reprojection_reference.cpp)
target_include_directories(mavi_ptru_reprojection_reference PUBLIC tools)
target_compile_options(mavi_ptru_reprojection_reference PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_ptru_reprojection_reference PUBLIC mavi_ptru_core)

add_executable(mavi_head_eval tools/head_eval_main.cpp)
target_compile_options(mavi_head_eval PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_head_eval PRIVATE mavi_ptru_core mavi_cli)
target_compile_definitions(mavi_head_eval PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(mavi_bench_reprojection tools/bench_reprojection_main.cpp)
target_compile_options(mavi_bench_reprojection PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_reprojection PRIVATE mavi_ptru_reprojection_reference mavi_opencv
  mavi_cli)

mavi_add_test(ptru_test SOURCES test/rotation_test.cpp test/head_mapping_test.cpp test/head_prediction_test.cpp test/reprojection_test.cpp
  test/latency_estimator_test.cpp LIBS mavi_ptru_core mavi_ptru_reprojection_reference)
target_compile_definitions(ptru_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# mavi::Ptru (robot) and mavi::HeadsetView (client; JPEG through mavi_jpeg, OpenCV for the PNG
# snapshot, in its .cpp only).
add_library(mavi_ptru STATIC component/ptru_component.cpp component/headset_view_component.cpp)
target_compile_options(mavi_ptru PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_ptru PUBLIC mavi_ptru_core mavi_runtime mavi_msgs
  PRIVATE mavi_robot_description mavi_geometry mavi_jpeg mavi_opencv)

mavi_add_test(ptru_component_test SOURCES test/ptru_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_ptru>")
mavi_add_test(headset_view_component_test SOURCES test/headset_view_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_ptru>" mavi_robot_description)
