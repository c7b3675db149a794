# The command line every executable shares (CLI11): --help, one-line usage errors with exit code 2,
# strictly parsed numbers with their ranges, and the DDS domain's resolution (--domain, then
# MAVI_DOMAIN_ID, then ROS_DOMAIN_ID). CLI11 is header-only; its header reaches only the mains.
find_package(CLI11 CONFIG REQUIRED)
add_library(mavi_cli STATIC src/cli.cpp)
target_include_directories(mavi_cli PUBLIC include)
target_compile_options(mavi_cli PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_cli PUBLIC CLI11::CLI11)

mavi_add_test(cli_test SOURCES test/cli_test.cpp LIBS mavi_cli)
