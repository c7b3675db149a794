# The embedded default hardware: simulated bus devices (and, later, the world they move in).
add_library(mavi_simulated_bus STATIC
  src/bus_from_layout.cpp
  src/linked_pty.cpp
  src/simulated_line.cpp
  src/socket_line_end.cpp
  src/mecanum_plant.cpp
  src/occupancy_map.cpp
  src/bus_line_server.cpp
  src/rplidar_emulator.cpp
  src/robot_body.cpp
  src/sensor_module_model.cpp
  src/servo_model.cpp
  src/simulated_bus.cpp
  src/sim_world.cpp
  src/azimuth_surfaces.cpp
  src/obstacle_grid.cpp
  src/stereo_renderer.cpp
  src/stereo_rows.cpp
  src/stereo_rows_avx2.cpp
  src/stereo_rows_avx512.cpp
  src/top_down_view.cpp
  src/world_regions.cpp
  src/simulated_device.cpp)
target_include_directories(mavi_simulated_bus PUBLIC include)
# The renderer's AVX2 and AVX-512 row passes (stereo_rows.hpp) give the bits of the SSE2 ones: no
# multiply-add fused where the target has FMA (GCC fuses by default in C++).
set_source_files_properties(src/stereo_rows_avx2.cpp src/stereo_rows_avx512.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_compile_options(mavi_simulated_bus PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_simulated_bus PUBLIC mavi_dcm_protocol mavi_lidar_protocol mavi_manipulator_core
  mavi_robot_description mavi_geometry PRIVATE yaml-cpp mavi_opencv)

mavi_add_test(sim_bus_test SOURCES test/simulated_bus_test.cpp test/bus_line_server_test.cpp test/servo_model_test.cpp
  test/world_test.cpp test/robot_body_test.cpp LIBS mavi_simulated_bus)
target_compile_definitions(sim_bus_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The renderer against the per-pixel reference it replaced (kept in test/ only), and its SIMD
# texture against the scalar one (a private header of src/).
mavi_add_test(stereo_renderer_test SOURCES test/stereo_renderer_test.cpp
  test/reference_stereo_renderer.cpp test/render_texture_test.cpp test/row_passes_test.cpp
  LIBS mavi_simulated_bus)
target_compile_definitions(stereo_renderer_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(stereo_renderer_test PRIVATE src)

add_executable(mavi_sim_bus src/sim_bus_main.cpp)
target_compile_options(mavi_sim_bus PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_sim_bus PRIVATE mavi_simulated_bus mavi_cli)

# The component: mavi::Simulator (link whole, as every component library).
add_library(mavi_sim STATIC component/simulator_component.cpp component/serving_thread.cpp)
target_include_directories(mavi_sim PUBLIC component)
target_compile_options(mavi_sim PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_sim PUBLIC mavi_simulated_bus mavi_runtime mavi_stereo_publisher PRIVATE mavi_ptru_core)

# The component on a simulated clock: its endpoints against its describe(), in each shape.
mavi_add_test(simulator_component_test SOURCES test/simulator_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>")
