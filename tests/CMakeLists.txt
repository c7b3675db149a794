# Cross-component and multi-process tests, and the benchmarks.

# The operator station in a browser, and its probe (before the tools' list below gathers them).
add_subdirectory(browser)

add_executable(mavi_bench_transport
  bench/bench_transport_main.cpp bench/bench_common.cpp bench/runtime_pair.cpp bench/raw_dds_pair.cpp)
target_compile_options(mavi_bench_transport PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_transport PRIVATE mavi_runtime mavi_cli)

add_executable(mavi_bench_timer bench/bench_timer_main.cpp)
target_compile_options(mavi_bench_timer PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_timer PRIVATE mavi_runtime mavi_cli)

mavi_add_test(multiprocess_test SOURCES multiprocess_test.cpp LIBS Threads::Threads)
target_include_directories(multiprocess_test PRIVATE ${CMAKE_SOURCE_DIR}/components/runtime/include)
target_compile_definitions(multiprocess_test PRIVATE MAVI_BRINGUP_PATH="$<TARGET_FILE:mavi_bringup>")
add_dependencies(multiprocess_test mavi_bringup)

mavi_add_test(dcm_sim_bus_test SOURCES dcm_sim_bus_test.cpp LIBS mavi_simulated_bus mavi_dcm_protocol)
target_compile_definitions(dcm_sim_bus_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The DCM on the simulated bus over a pty, in one process: the benchmark and the integration test.
add_library(mavi_dcm_on_sim_bus STATIC dcm_on_sim_bus.cpp)
target_compile_options(mavi_dcm_on_sim_bus PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_dcm_on_sim_bus PUBLIC mavi_runtime
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>")

add_executable(mavi_bench_dcm bench/bench_dcm_main.cpp)
target_compile_options(mavi_bench_dcm PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_dcm PRIVATE mavi_dcm_on_sim_bus mavi_cli)

mavi_add_test(dcm_bus_cycle_test SOURCES dcm_bus_cycle_test.cpp LIBS mavi_simulated_bus mavi_dcm_protocol)
target_compile_definitions(dcm_bus_cycle_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mavi_add_test(dcm_bus_faults_test SOURCES dcm_bus_faults_test.cpp LIBS mavi_simulated_bus mavi_dcm_protocol)
target_compile_definitions(dcm_bus_faults_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

mavi_add_test(dcm_integration_test SOURCES dcm_integration_test.cpp
  LIBS mavi_simulated_bus "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>")
target_compile_definitions(dcm_integration_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

mavi_add_test(sim_drive_test SOURCES sim_drive_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>")

mavi_add_test(lidar_test SOURCES lidar_test.cpp LIBS mavi_simulated_bus "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_lidar>")
target_compile_definitions(lidar_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(mavi_bench_render bench/bench_render_main.cpp)
target_compile_options(mavi_bench_render PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_render PRIVATE mavi_simulated_bus mavi_runtime mavi_opencv mavi_cli)

# libturbojpeg (mavi_jpeg) against OpenCV's JPEG path on rendered 640 x 480 pictures.
add_executable(mavi_bench_jpeg bench/bench_jpeg_main.cpp)
target_compile_options(mavi_bench_jpeg PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_jpeg PRIVATE mavi_jpeg mavi_simulated_bus mavi_runtime mavi_opencv mavi_cli)

mavi_add_test(sim_clock_test SOURCES sim_clock_test.cpp LIBS mavi_dcm_protocol "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>")

add_executable(mavi_bench_kinematics bench/bench_kinematics_main.cpp)
target_compile_options(mavi_bench_kinematics PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_kinematics PRIVATE mavi_locomotion_core mavi_manipulator_core mavi_cli)

mavi_add_test(square_odometry_test SOURCES square_odometry_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_collision_monitor>")

# The wheel radius of params/mavi.urdf drives the simulated base and the odometry together (real
# time, ~25 s).
mavi_add_test(wheel_radius_test SOURCES wheel_radius_test.cpp PROCESSORS 2
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_collision_monitor>")

# The arm on the simulated robot: a Cartesian move, compliance, the grippers (real time, ~25 s).
mavi_add_test(arm_sim_test SOURCES arm_sim_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_manipulator>")
target_compile_definitions(arm_sim_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The emergency stop on the simulated robot: the base at 0.3 m/s and the arm moving, stopped and
# held under teleop, then released (real time, ~7 s).
mavi_add_test(estop_sim_test SOURCES estop_sim_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_collision_monitor>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_manipulator>")

# The head on the simulated robot: HMD orientations move the PTRU, the head IMU agrees (~6 s).
mavi_add_test(ptru_sim_test SOURCES ptru_sim_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_ptru>")

# Navigation on the simulated robot: five goals through the flat's doors, and a box dropped on the
# path (real time, a few minutes; the SLAM's localization and the planner keep both cores busy).
mavi_add_test(navigation_sim_test SOURCES navigation_sim_test.cpp PROCESSORS 2 TIMEOUT 1800
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_collision_monitor>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_lidar>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_mapping>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_navigator>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_robot_state_publisher>")

# The stereo pair over JPEG in one process: the StereoPublisher's messages into mavi::HeadsetView.
mavi_add_test(stereo_jpeg_round_trip_test SOURCES stereo_jpeg_round_trip_test.cpp
  LIBS mavi_stereo_publisher mavi_jpeg "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_ptru>" mavi_robot_description)

# params/mavi.urdf's arm and head chains against the manipulator's and the PTRU's own kinematics.
mavi_add_test(urdf_kinematics_test SOURCES urdf_kinematics_test.cpp
  LIBS mavi_robot_description mavi_manipulator_core mavi_ptru_core)
target_compile_definitions(urdf_kinematics_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The tf tree of params/sim.yaml running for 10 s in real time: every frame id published resolves
# to base_link. Linked with whatever the bringup links, so that every component type the launch
# names is there (a component added to the bringup needs nothing here).
get_target_property(_mavi_bringup_libs mavi_bringup LINK_LIBRARIES)
mavi_add_test(tf_tree_test SOURCES tf_tree_test.cpp PROCESSORS 2
  LIBS ${_mavi_bringup_libs} mavi_transform_tree)

# Every component type the bringup links creates exactly the topics its description declares
# (issue 17: topics declared once), built with make run's parameters.
mavi_add_test(describe_test SOURCES describe_test.cpp LIBS ${_mavi_bringup_libs})

# Every executable's command line (issue 17; mavi/cli/cli.hpp): `--help` exits 0 with the usage on
# stdout; a bad argument exits 2 with one line on stderr naming it. The tools are listed by
# $<TARGET_FILE:...>, so that a renamed or removed one fails the configuration, and
# CommandLine.EveryToolIsListed fails when an executable target that is not a test (it links no
# gtest_main) is missing from the list. mavi_fuzz_dcm_decoder is a test (DcmDecoderFuzz) that keeps
# libFuzzer's flags.
set(MAVI_TOOLS mavi_bringup mavi_drive mavi_arm mavi_goal mavi_head mavi_estop mavi_sim_bus mavi_slam_offline
  mavi_plan_offline mavi_bench_planner mavi_head_eval mavi_bench_transport mavi_bench_timer
  mavi_bench_dcm mavi_bench_render mavi_bench_kinematics mavi_bench_dcm_decoder mavi_bench_jpeg
  mavi_bench_reprojection mavi_bench_station mavi_station_probe)

# mavi_command_line_test(<tool> <case> <exit code> <regex> [ARGS "..."] [ENV VAR=value ...])
function(mavi_command_line_test tool case code match)
  cmake_parse_arguments(ARG "" "ARGS" "ENV" ${ARGN})
  add_test(NAME CommandLine.${tool}.${case}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${tool}> "-DARGS=${ARG_ARGS}"
                   -DCODE=${code} "-DMATCH=${match}" -P ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.cmake)
  # No test depends on the shell's domain variables unless it sets them.
  set_tests_properties(CommandLine.${tool}.${case} PROPERTIES TIMEOUT 90
    ENVIRONMENT_MODIFICATION "MAVI_DOMAIN_ID=unset:;ROS_DOMAIN_ID=unset:")
  foreach(assignment IN LISTS ARG_ENV)  # after the unsets: ENVIRONMENT would come before them
    string(REGEX REPLACE "^([^=]*)=" "\\1=set:" modification "${assignment}")
    set_property(TEST CommandLine.${tool}.${case} APPEND PROPERTY ENVIRONMENT_MODIFICATION
                 "${modification}")
  endforeach()
endfunction()

foreach(tool IN LISTS MAVI_TOOLS)
  mavi_command_line_test(${tool} Help 0 "Usage: ${tool}" ARGS "--help")
  mavi_command_line_test(${tool} UnknownOption 2 "^${tool}: .*--no-such-option" ARGS "--no-such-option")
endforeach()

# Each tool's own checks, one or two apiece: a value out of its range, of the wrong type, missing.
mavi_command_line_test(mavi_bringup DomainOutOfRange 2 "--domain: '999'" ARGS "x.yaml --domain 999")
mavi_command_line_test(mavi_bringup BadDomainVariable 2 "MAVI_DOMAIN_ID = 'abc'" ARGS "x.yaml"
  ENV MAVI_DOMAIN_ID=abc)
mavi_command_line_test(mavi_bringup ProcessNeedsHost 2 "--process requires --host" ARGS "x.yaml --process p")
mavi_command_line_test(mavi_bringup ListStandsAlone 2 "--list takes nothing else" ARGS "--list --stats")
mavi_command_line_test(mavi_bringup List 0 "mavi::Dcm" ARGS "--list")
mavi_command_line_test(mavi_drive SecondsOutOfRange 2 "--seconds: '0' is not a number in" ARGS "--seconds 0")
mavi_command_line_test(mavi_drive MissingValue 2 "--vx: 1 required FLOAT missing" ARGS "--vx")
mavi_command_line_test(mavi_drive BadRosDomainVariable 2 "ROS_DOMAIN_ID = '300'" ENV ROS_DOMAIN_ID=300)
mavi_command_line_test(mavi_arm NoCommand 2 "what to do" ARGS "--timeout 5")
mavi_command_line_test(mavi_arm PoseNotANumber 2 "z: 'x' is not a number" ARGS "pose 0.5 -0.2 x")
mavi_command_line_test(mavi_arm PoseHalfAnOrientation 2 "pitch requires roll" ARGS "pose 0.5 -0.2 0.5 0.1")
mavi_command_line_test(mavi_arm BadJointGoal 2 "goals: 'elbow' is not NAME=VALUE" ARGS "joints elbow")
mavi_command_line_test(mavi_arm GripperWidthNeedsW 2 "width takes W" ARGS "gripper width --force 5")
mavi_command_line_test(mavi_arm BadDomainVariable 2 "MAVI_DOMAIN_ID = '1.5'" ARGS "stop" ENV MAVI_DOMAIN_ID=1.5)
mavi_command_line_test(mavi_goal NegativeXAndBadYaw 2 "yaw: 'north' is not a number" ARGS "-1.5 -2 north")
mavi_command_line_test(mavi_goal MissingY 2 "y is required" ARGS "3.0")
mavi_command_line_test(mavi_goal TimeoutOutOfRange 2 "--timeout: '0'" ARGS "1 2 --timeout 0")
mavi_command_line_test(mavi_estop NoState 2 "state is required" ARGS "--wait 1")
mavi_command_line_test(mavi_estop BadState 2 "state: maybe not in" ARGS "maybe")
mavi_command_line_test(mavi_estop WaitOutOfRange 2 "--wait: '0'" ARGS "on --wait 0")
mavi_command_line_test(mavi_head AnglesOrTrace 2 "--pan-deg excludes --trace" ARGS "--pan-deg 4 --trace t.csv")
mavi_command_line_test(mavi_head NothingToPlay 2 "give angles" ARGS "--seconds 2")
mavi_command_line_test(mavi_head PanNotANumber 2 "--pan-deg: 'left' is not a number" ARGS "--pan-deg left")
mavi_command_line_test(mavi_sim_bus LinkRequired 2 "--link is required" ARGS "--bus b.yaml")
mavi_command_line_test(mavi_sim_bus RemoveOutOfRange 2 "--remove: '300' is not an integer" ARGS "--bus b --link l --remove 3 --remove 300")
mavi_command_line_test(mavi_sim_bus BadHardwareError 2 "--hardware-error: '5' is not ID:BITS" ARGS "--bus b --link l --hardware-error 5")
mavi_command_line_test(mavi_slam_offline ParticlesOutOfRange 2 "--particles: '0'" ARGS "--log x --particles 0")
mavi_command_line_test(mavi_slam_offline UnknownSlamParameter 2 "--set: unknown SLAM parameter 'foo'" ARGS "--log x --set foo=1")
mavi_command_line_test(mavi_slam_offline RunsOnALog 0 "realtime_factor=" ARGS
  "--log ${CMAKE_SOURCE_DIR}/tests/data/intel_first600.clf --particles 3 --seed 2 --set resolution=0.1 --quiet")
mavi_command_line_test(mavi_plan_offline BadPose 2 "--start: '1,2' is not x,y,yaw" ARGS "--map m --start 1,2 --goal 1,2,3")
mavi_command_line_test(mavi_plan_offline UnknownPlanner 2 "--planner: 'astar' is not a planner" ARGS "--map m --start -1,2,0 --goal 1,2,3 --planner astar")
mavi_command_line_test(mavi_bench_planner UnknownPlanner 2 "--planners: 'astar'" ARGS "--planners rrtstar,astar")
mavi_command_line_test(mavi_bench_planner RunsOutOfRange 2 "--runs: '0'" ARGS "--runs 0")
mavi_command_line_test(mavi_head_eval NoTrace 2 "traces is required" ARGS "--latency-ms 50")
mavi_command_line_test(mavi_head_eval UnknownPredictor 2 "--predictor: magic" ARGS "t.csv --predictor magic")
mavi_command_line_test(mavi_head_eval ReplaysTraces 0 "mean latency_ms=50" ARGS
  "${CMAKE_SOURCE_DIR}/tests/data/head_sinusoids.csv ${CMAKE_SOURCE_DIR}/tests/data/head_saccades.csv --latency-ms 50")
mavi_command_line_test(mavi_bench_transport DomainAboveRawDdsRoom 2 "--domain: '232'" ARGS "--domain 232")
mavi_command_line_test(mavi_bench_transport UnknownCase 2 "--only: shm" ARGS "--only shm")
mavi_command_line_test(mavi_bench_timer SecondsOutOfRange 2 "seconds: '0'" ARGS "0")
mavi_command_line_test(mavi_bench_dcm CorruptOutOfRange 2 "--corrupt: '2'" ARGS "--corrupt 2")
mavi_command_line_test(mavi_bench_render PairsOutOfRange 2 "--pairs: '0'" ARGS "--pairs 0")
mavi_command_line_test(mavi_bench_jpeg QualityOutOfRange 2 "--quality: '0'" ARGS "--quality 0")
mavi_command_line_test(mavi_bench_reprojection FramesOutOfRange 2 "--frames: '0'" ARGS "--frames 0")
mavi_command_line_test(mavi_bench_reprojection PrintsBothCameras 0 "camera=fisheye mean_abs_diff_grey="
  ARGS "--frames 1 --repeats 1 --view-width 64 --view-height 48")
mavi_command_line_test(mavi_bench_station SecondsOutOfRange 2 "--seconds: '1'" ARGS "--seconds 1")
mavi_command_line_test(mavi_bench_kinematics StrayArgument 2 "not expected: 5" ARGS "5")
mavi_command_line_test(mavi_bench_dcm_decoder StrayArgument 2 "not expected: extra" ARGS "extra")
mavi_command_line_test(mavi_bench_dcm_decoder BenchmarkFlagsPassThrough 0 "BM_DecodeStatusStream"
  ARGS "--benchmark_min_time=0.01 --benchmark_format=csv")

# Every executable target of the tree, gathered here (tests/ is added last), against the list.
function(mavi_executables_under dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(found)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    get_target_property(libs ${t} LINK_LIBRARIES)
    if(type STREQUAL "EXECUTABLE" AND NOT "GTest::gtest_main" IN_LIST libs)
      list(APPEND found ${t})
    endif()
  endforeach()
  foreach(sub IN LISTS subdirs)
    mavi_executables_under(${sub} below)
    list(APPEND found ${below})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
mavi_executables_under(${CMAKE_SOURCE_DIR} MAVI_EXECUTABLES)
set(MAVI_UNLISTED_TOOLS ${MAVI_EXECUTABLES})
list(REMOVE_ITEM MAVI_UNLISTED_TOOLS ${MAVI_TOOLS})
list(JOIN MAVI_UNLISTED_TOOLS " " MAVI_UNLISTED_TOOLS)
add_test(NAME CommandLine.EveryToolIsListed
         COMMAND ${CMAKE_COMMAND} "-DUNLISTED=${MAVI_UNLISTED_TOOLS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.cmake)
