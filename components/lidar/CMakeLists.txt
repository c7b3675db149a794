# The RPLIDAR driver. Library (no DDS): the serial protocol and the revolution assembler, shared
# with the simulator's emulator. component/: mavi::Lidar (link whole).
add_library(mavi_lidar_protocol STATIC src/rplidar_protocol.cpp src/scan_assembler.cpp)
target_include_directories(mavi_lidar_protocol PUBLIC include)
target_compile_options(mavi_lidar_protocol PRIVATE ${MAVI_WARNINGS})

mavi_add_test(lidar_protocol_test SOURCES test/rplidar_protocol_test.cpp test/scan_assembler_test.cpp LIBS mavi_lidar_protocol)

add_library(mavi_lidar STATIC component/lidar_component.cpp)
target_include_directories(mavi_lidar PUBLIC component)
target_compile_options(mavi_lidar PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_lidar PUBLIC mavi_lidar_protocol mavi_serial mavi_runtime mavi_msgs)

# The component built as the bringup builds it: its endpoints against its describe().
mavi_add_test(lidar_component_test SOURCES test/lidar_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_lidar>")
