# Laser SLAM. Library (no DDS, Eigen only): the tiled maps, the scan matcher, the particle filter,
# CARMEN logs, the relation metric, map_server files. tools/: mavi_slam_offline. component/: mavi::Mapping.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mavi_mapping_core STATIC src/tiled_map.cpp src/scan_matcher.cpp src/parallel_for.cpp src/rbpf_slam.cpp
  src/laser_scan.cpp src/laser_odometry.cpp src/carmen_log.cpp src/relation_metric.cpp src/map_io.cpp src/slam_params_io.cpp)
target_include_directories(mavi_mapping_core PUBLIC include)
target_compile_options(mavi_mapping_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_mapping_core PUBLIC Eigen3::Eigen mavi_geometry Threads::Threads PRIVATE yaml-cpp)

add_executable(mavi_slam_offline tools/slam_offline_main.cpp)
target_compile_options(mavi_slam_offline PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_slam_offline PRIVATE mavi_mapping_core mavi_opencv mavi_cli)

# The full benchmark logs live outside the repository (../shared/data); the tests that read them
# are compiled in only where they are, and a short slice of Intel is in tests/data for the rest.
set(MAVI_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "the shared benchmark data")
mavi_add_test(mapping_test SOURCES test/tiled_map_test.cpp test/scan_matcher_test.cpp test/rbpf_slam_test.cpp
  test/laser_odometry_test.cpp test/carmen_log_test.cpp test/relation_metric_test.cpp test/map_io_test.cpp LIBS mavi_mapping_core
  PROCESSORS 2)  # the filter runs on two threads
target_compile_definitions(mapping_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(EXISTS "${MAVI_DATA_DIR}/slam/intel.clf")
  target_compile_definitions(mapping_test PRIVATE MAVI_DATA_DIR="${MAVI_DATA_DIR}")
endif()

# mavi::Mapping (link whole).
add_library(mavi_mapping STATIC component/mapping_component.cpp)
target_compile_options(mavi_mapping PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_mapping PUBLIC mavi_mapping_core mavi_runtime mavi_msgs PRIVATE mavi_geometry mavi_transform_tree yaml-cpp)

mavi_add_test(mapping_component_test SOURCES test/mapping_component_test.cpp LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_mapping>"
  PROCESSORS 2)
