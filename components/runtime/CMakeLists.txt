add_library(mavi_runtime STATIC
  src/clock.cpp
  src/dds_transport.cpp
  src/dds_transport_tuning.cpp
  src/diagnostics.cpp
  src/diagnostics_publisher.cpp
  src/executor.cpp
  src/latency_stats.cpp
  src/logger.cpp
  src/parameter_yaml.cpp
  src/parameters.cpp
  src/port.cpp
  src/params_path.cpp
  src/qos.cpp
  src/registry.cpp
  src/runtime.cpp
  src/timer.cpp
  src/topic_channel.cpp
  src/topic_name.cpp
)
target_include_directories(mavi_runtime PUBLIC include)
target_compile_options(mavi_runtime PRIVATE ${MAVI_WARNINGS})
target_compile_definitions(mavi_runtime PRIVATE MAVI_PARAMS_DIR="${CMAKE_SOURCE_DIR}/params")
target_link_libraries(mavi_runtime
  PUBLIC mavi_msgs fastrtps fastcdr Threads::Threads
  PRIVATE yaml-cpp)

mavi_add_test(runtime_test
  SOURCES
    test/clock_test.cpp
    test/executor_test.cpp
    test/parameters_test.cpp
    test/qos_test.cpp
    test/port_test.cpp
    test/intra_process_test.cpp
    test/publish_observer_test.cpp
    test/dds_transport_test.cpp
  LIBS mavi_runtime yaml-cpp)
target_compile_definitions(runtime_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
