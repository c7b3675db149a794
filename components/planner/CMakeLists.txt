# The planner. Libraries (no DDS): the motion control (below; no OMPL), and the planning core
# (OMPL). The collision monitor is a component of its own (components/collision_monitor).

# The path follower.
add_library(mavi_motion_control STATIC src/path_follower.cpp)
target_include_directories(mavi_motion_control PUBLIC include)
target_compile_options(mavi_motion_control PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_motion_control PUBLIC mavi_geometry)
mavi_add_test(motion_control_test SOURCES test/path_follower_test.cpp LIBS mavi_motion_control)

# The planning core (OMPL and Boost in its .cpp files only, never in its headers): the planning
# map (footprint, distance transform, cost), the OMPL planning, the grid reference.
find_package(ompl REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)  # OMPL's headers use it (ProjectionEvaluator.h)
# omplConfig.cmake appends Boost's link-time names (libboost_serialization.so, ...), which Debian
# ships only in Boost's -dev packages, and "ode"; libompl.so records the Boost libraries it needs
# itself, so the library alone is linked.
set(MAVI_OMPL_LIBRARY ${OMPL_LIBRARIES})
list(FILTER MAVI_OMPL_LIBRARY INCLUDE REGEX "libompl")
add_library(mavi_planner_core STATIC src/distance_transform.cpp src/planning_map.cpp src/path_check.cpp src/path_blocking.cpp
  src/grid_reference.cpp src/planner.cpp src/ompl_run_scope.cpp src/footprint_checkers.cpp
  src/clearance_objective.cpp src/deterministic_prm_star.cpp src/guide_route.cpp src/guided_sampler.cpp src/path_relaxation.cpp
  src/steady_headings.cpp)
target_include_directories(mavi_planner_core PUBLIC include)
target_include_directories(mavi_planner_core SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_options(mavi_planner_core PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_planner_core PUBLIC mavi_mapping_core mavi_geometry PRIVATE ${MAVI_OMPL_LIBRARY} Eigen3::Eigen)

# Maps made in code: the benchmark's office floor, the tests' rooms (tools/floor_plan.hpp).
add_library(mavi_planner_floor_plan STATIC tools/floor_plan.cpp)
target_include_directories(mavi_planner_floor_plan PUBLIC tools)
target_compile_options(mavi_planner_floor_plan PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_planner_floor_plan PUBLIC mavi_mapping_core)

add_executable(mavi_plan_offline tools/plan_offline_main.cpp tools/plan_png.cpp)
target_compile_options(mavi_plan_offline PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_plan_offline PRIVATE mavi_planner_core mavi_opencv mavi_cli)

add_executable(mavi_bench_planner tools/bench_planner_main.cpp)
target_compile_options(mavi_bench_planner PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bench_planner PRIVATE mavi_planner_core mavi_planner_floor_plan mavi_cli)

mavi_add_test(planner_test SOURCES test/distance_transform_test.cpp test/planning_map_test.cpp
  test/grid_reference_test.cpp test/planner_test.cpp test/path_blocking_test.cpp LIBS mavi_planner_core mavi_planner_floor_plan PROCESSORS 1)

# mavi::Navigator (link whole): goal_pose to cmd_vel/navigation.
add_library(mavi_navigator STATIC component/navigator_component.cpp component/navigator_planning.cpp
  component/navigator_following.cpp)
target_compile_options(mavi_navigator PRIVATE ${MAVI_WARNINGS})
target_include_directories(mavi_navigator PUBLIC include)
target_link_libraries(mavi_navigator PUBLIC mavi_planner_core mavi_motion_control mavi_runtime mavi_msgs mavi_geometry
  PRIVATE mavi_robot_description mavi_transform_tree)
mavi_add_test(navigator_component_test SOURCES test/navigator_component_test.cpp test/steady_headings_test.cpp LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_navigator>")
target_compile_definitions(navigator_component_test PRIVATE MAVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
