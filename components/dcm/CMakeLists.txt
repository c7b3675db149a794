# The Device Communication Manager. The protocol library (codec, decoder, control tables, bus
# layout, bus master, the joints' limits from the robot description) has no DDS in it; the serial
# port it drives is components/serial's.
add_library(mavi_dcm_protocol STATIC
  src/bus_cycle.cpp
  src/bus_layout.cpp
  src/bus_master.cpp
  src/cycle_plan.cpp
  src/control_table.cpp
  src/crc16.cpp
  src/decoder.cpp
  src/joint_conversion.cpp
  src/joint_goals.cpp
  src/joint_limits.cpp
  src/packet.cpp
  src/protocol.cpp
  src/sensor_decoding.cpp
  src/servo_info.cpp
)
target_include_directories(mavi_dcm_protocol PUBLIC include)
target_compile_options(mavi_dcm_protocol PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_dcm_protocol PUBLIC mavi_serial PRIVATE yaml-cpp mavi_robot_description)

mavi_add_test(dcm_protocol_test
  SOURCES test/crc16_test.cpp test/packet_test.cpp test/decoder_test.cpp
          test/bus_layout_test.cpp test/joint_conversion_test.cpp test/cycle_plan_test.cpp
          test/sensor_decoding_test.cpp test/joint_goals_test.cpp test/joint_limits_test.cpp
          test/servo_info_test.cpp
  LIBS mavi_dcm_protocol mavi_robot_description)
target_compile_definitions(dcm_protocol_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The decoder's libFuzzer target needs clang (Debian's clang with libclang-rt-14-dev); it is built
# by a direct clang++ call so the rest of the tree keeps its compiler. The test runs it for
# MAVI_FUZZ_SECONDS (60 by default; longer by hand: build/bin/mavi_fuzz_dcm_decoder -max_total_time=3600).
find_program(MAVI_CLANGXX NAMES clang++ clang++-14)
set(MAVI_FUZZ_SECONDS 60 CACHE STRING "How long the fuzz test runs the decoder fuzzer")
if(MAVI_CLANGXX)
  set(_fuzz_sources
    ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/decoder_fuzzer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/crc16.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/decoder.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/packet.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/protocol.cpp)
  set(_fuzzer ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/mavi_fuzz_dcm_decoder)
  add_custom_command(
    OUTPUT ${_fuzzer}
    COMMAND ${MAVI_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined -I${CMAKE_CURRENT_SOURCE_DIR}/include ${_fuzz_sources} -o ${_fuzzer}
    DEPENDS ${_fuzz_sources}
    COMMENT "clang++ -fsanitize=fuzzer: mavi_fuzz_dcm_decoder"
    VERBATIM)
  add_custom_target(mavi_fuzz_dcm_decoder ALL DEPENDS ${_fuzzer})
  add_test(NAME DcmDecoderFuzz
           COMMAND ${_fuzzer} -seed=1 -max_total_time=${MAVI_FUZZ_SECONDS} -max_len=2048 -print_final_stats=1)
  set_tests_properties(DcmDecoderFuzz PROPERTIES TIMEOUT 600)
else()
  message(FATAL_ERROR "clang++ not found: the DCM decoder fuzz test needs it (scripts/install-deps.sh installs clang and libclang-rt-14-dev)")
endif()

add_executable(mavi_bench_dcm_decoder bench/decoder_bench.cpp)
target_compile_options(mavi_bench_dcm_decoder PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_dcm_decoder PRIVATE mavi_dcm_protocol benchmark::benchmark mavi_cli)

# The component (the middleware side): mavi::Dcm. Linked whole into executables so that its
# registration is kept: target_link_libraries(x PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>")
add_library(mavi_dcm STATIC component/dcm_component.cpp)
target_include_directories(mavi_dcm PUBLIC component)
target_compile_options(mavi_dcm PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_dcm PUBLIC mavi_dcm_protocol mavi_runtime mavi_msgs PRIVATE mavi_robot_description)

# The component built as the bringup builds it: its endpoints against its describe().
mavi_add_test(dcm_component_test SOURCES test/dcm_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>")
