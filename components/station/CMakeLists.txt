# The operator's station (client host): one web page (web/, plain HTML, CSS and ES modules) served
# over HTTP, and a WebSocket that bridges it to the robot's topics (PROTOCOL.md).
# Libraries (no DDS):
#   mavi_station_core    the control messages (nlohmann::json), the driver lease, the dead-man, the
#                        web root, the binary frames, the token, the proximity ring (on the collision
#                        monitor's obstacle points), the distance left, the haptic cues, the
#                        downlink latency, the scan in map, the named poses;
#   mavi_station_server  HTTP and WebSocket (Boost.Beast and Asio, header-only, in its .cpp only).
# component/: mavi::OperatorStation (link whole). bench/: mavi_bench_station.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(mavi_station_core STATIC src/control_message.cpp src/driver_lease.cpp src/web_root.cpp
  src/binary_frame.cpp src/token.cpp src/proximity.cpp src/path_progress.cpp src/haptic_cues.cpp
  src/downlink_latency.cpp src/scan_points.cpp src/named_poses.cpp)
target_include_directories(mavi_station_core PUBLIC include)
target_compile_options(mavi_station_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_station_core PUBLIC mavi_collision_monitor_core
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp)

add_library(mavi_station_server STATIC src/station_server.cpp)
target_compile_options(mavi_station_server PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_station_server PUBLIC mavi_station_core Threads::Threads
  PRIVATE Boost::headers)

mavi_add_test(station_test SOURCES test/control_message_test.cpp test/driver_lease_test.cpp
  test/command_watchdog_test.cpp test/web_root_test.cpp test/binary_frame_test.cpp
  test/token_test.cpp test/proximity_test.cpp test/path_progress_test.cpp test/haptic_cues_test.cpp
  test/downlink_latency_test.cpp test/scan_points_test.cpp test/named_poses_test.cpp
  LIBS mavi_station_core mavi_manipulator_core mavi_robot_description)
target_compile_definitions(station_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# A real page for the tests and the benchmark: Beast's HTTP and WebSocket client, with time limits.
add_library(mavi_station_test_client STATIC test/ws_test_client.cpp)
target_include_directories(mavi_station_test_client PUBLIC test)
target_compile_options(mavi_station_test_client PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_station_test_client PRIVATE Boost::headers Threads::Threads)

# The server against a real client, on 127.0.0.1 and a free port.
mavi_add_test(station_server_test SOURCES test/station_server_test.cpp
  LIBS mavi_station_server mavi_station_test_client)

add_library(mavi_station STATIC component/operator_station_component.cpp
  component/operator_station_commands.cpp component/operator_station_description.cpp
  component/page_messages.cpp component/video_frames.cpp)
target_compile_options(mavi_station PRIVATE ${MAVI_WARNINGS})
target_compile_definitions(mavi_station PRIVATE
  MAVI_STATION_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/web")
target_link_libraries(mavi_station PUBLIC mavi_station_server mavi_runtime mavi_msgs
  PRIVATE mavi_station_core mavi_jpeg mavi_geometry mavi_robot_description mavi_transform_tree
  nlohmann_json::nlohmann_json)

mavi_add_test(operator_station_component_test SOURCES test/operator_station_commands_test.cpp
  test/operator_station_feeds_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_station>" mavi_station_test_client
  mavi_robot_description nlohmann_json::nlohmann_json)

# mavi_bench_station: the station streaming two 640 x 480 streams to one page, its CPU and JPEG.
add_executable(mavi_bench_station bench/bench_station_main.cpp)
target_compile_options(mavi_bench_station PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_station PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_station>"
  mavi_station_test_client mavi_simulated_bus mavi_runtime mavi_cli nlohmann_json::nlohmann_json)
