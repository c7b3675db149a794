# The serial port (termios2, exclusive use, reads with a deadline, low latency; or a simulated
# line on a Unix socket): the one room that opens a tty,
# shared by the DCM's bus master and the lidar driver. No protocol, no DDS.
add_library(mavi_serial STATIC src/serial_port.cpp src/socket_line_port.cpp src/low_latency.cpp)
target_include_directories(mavi_serial PUBLIC include)
target_compile_options(mavi_serial PRIVATE ${MAVI_WARNINGS})

# util: openpty, for the pseudo-terminal the tests open the port on.
mavi_add_test(serial_port_test SOURCES test/serial_port_test.cpp LIBS mavi_serial util)
