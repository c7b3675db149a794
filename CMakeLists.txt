cmake_minimum_required(VERSION 3.25)
project(mavi VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# ccache, where installed (scripts/install-deps.sh does): a clean checkout rebuilds in a fraction
# of the time when the sources are unchanged.
find_program(MAVI_CCACHE ccache)
if(MAVI_CCACHE)
  # Paths taken relative to the checkout, so that two checkouts (a CI clone) share the cache.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
                                  ${MAVI_CCACHE})
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
# OpenCV from Debian's per-module packages (libopencv-{core,imgproc,imgcodecs,videoio}-dev): they
# ship the headers and libraries but not OpenCVConfig.cmake, which only the libopencv-dev meta
# package brings, together with some 90 packages this project does not use. Hence a target by hand.
find_path(MAVI_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(mavi_opencv INTERFACE)
target_include_directories(mavi_opencv SYSTEM INTERFACE ${MAVI_OPENCV_INCLUDE_DIR})
foreach(_module core imgproc imgcodecs videoio)
  find_library(MAVI_OPENCV_${_module} opencv_${_module} REQUIRED)
  target_link_libraries(mavi_opencv INTERFACE ${MAVI_OPENCV_${_module}})
endforeach()

enable_testing()
include(GoogleTest)

# The tree stays formatted (.clang-format): a test of its own, so that `make test` fails on a file
# that is not.
add_test(NAME FormatCheck COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-format.sh)

# Warnings for our own code only (generated message code is compiled without them).
set(MAVI_WARNINGS -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)

# mavi_add_test(<name> SOURCES ... LIBS ... [PROCESSORS n] [TIMEOUT s]): a GoogleTest executable registered
# with ctest. PROCESSORS: the cores each of its tests keeps busy, so that `ctest -j` runs nothing
# beside a test that fills the machine (the real-time tests miss their cycles next to one).
function(mavi_add_test name)
  cmake_parse_arguments(ARG "" "PROCESSORS;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_PROCESSORS)
    set(ARG_PROCESSORS 1)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${MAVI_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 30
                       PROPERTIES TIMEOUT ${ARG_TIMEOUT} PROCESSORS ${ARG_PROCESSORS})
endfunction()

add_subdirectory(idl)
add_subdirectory(components/runtime)
add_subdirectory(components/geometry)
add_subdirectory(components/serial)
add_subdirectory(components/cli)
add_subdirectory(components/robot)
add_subdirectory(components/demo)
add_subdirectory(components/dcm)
add_subdirectory(components/lidar)
add_subdirectory(components/codec)
add_subdirectory(components/camera)
add_subdirectory(components/locomotion)
add_subdirectory(components/collision_monitor)
add_subdirectory(components/manipulator)
add_subdirectory(components/ptru)
add_subdirectory(components/mapping)
add_subdirectory(components/planner)
add_subdirectory(components/station)
add_subdirectory(components/sim)
add_subdirectory(bringup)
add_subdirectory(tests)
