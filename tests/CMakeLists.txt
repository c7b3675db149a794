# Cross-component and multi-process tests, and the benchmarks.

add_executable(mavi_bench_transport
  bench/bench_transport_main.cpp bench/bench_common.cpp bench/runtime_pair.cpp bench/raw_dds_pair.cpp)
target_compile_options(mavi_bench_transport PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_transport PRIVATE mavi_runtime)

add_executable(mavi_bench_timer bench/bench_timer_main.cpp)
target_compile_options(mavi_bench_timer PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_timer PRIVATE mavi_runtime)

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
target_link_libraries(mavi_bench_dcm PRIVATE mavi_dcm_on_sim_bus)

mavi_add_test(dcm_bus_cycle_test SOURCES dcm_bus_cycle_test.cpp LIBS mavi_simulated_bus mavi_dcm_protocol)
target_compile_definitions(dcm_bus_cycle_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

mavi_add_test(dcm_integration_test SOURCES dcm_integration_test.cpp
  LIBS mavi_simulated_bus "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>")
target_compile_definitions(dcm_integration_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

mavi_add_test(sim_drive_test SOURCES sim_drive_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>")

mavi_add_test(lidar_test SOURCES lidar_test.cpp LIBS mavi_simulated_bus "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_lidar>")
target_compile_definitions(lidar_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(mavi_bench_render bench/bench_render_main.cpp)
target_compile_options(mavi_bench_render PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_render PRIVATE mavi_simulated_bus mavi_runtime mavi_opencv)

mavi_add_test(sim_clock_test SOURCES sim_clock_test.cpp LIBS mavi_dcm_protocol "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>")

add_executable(mavi_bench_kinematics bench/bench_kinematics_main.cpp)
target_compile_options(mavi_bench_kinematics PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_kinematics PRIVATE mavi_locomotion_core mavi_manipulator_core)

mavi_add_test(square_odometry_test SOURCES square_odometry_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>")

# The arm on the simulated robot: a Cartesian move, compliance, the grippers (real time, ~25 s).
mavi_add_test(arm_sim_test SOURCES arm_sim_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_manipulator>")
target_compile_definitions(arm_sim_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The head on the simulated robot: HMD orientations move the PTRU, the head IMU agrees (~6 s).
mavi_add_test(ptru_sim_test SOURCES ptru_sim_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_ptru>")

# Navigation on the simulated robot: five goals through the flat's doors, and a box dropped on the
# path (real time, a few minutes; the SLAM's localization and the planner keep both cores busy).
mavi_add_test(navigation_sim_test SOURCES navigation_sim_test.cpp PROCESSORS 2 TIMEOUT 1800
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_lidar>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_mapping>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_navigator>"
       "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_robot_state_publisher>")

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
