add_library(mavi_launch STATIC src/launch_file.cpp src/process_runner.cpp)
target_include_directories(mavi_launch PUBLIC src)
target_compile_options(mavi_launch PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_launch PUBLIC mavi_runtime PRIVATE yaml-cpp)

add_executable(mavi_bringup src/main.cpp)
target_compile_options(mavi_bringup PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_bringup PRIVATE mavi_launch mavi_cli "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_demo>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_dcm>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_sim>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_lidar>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_camera>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_locomotion>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_collision_monitor>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_manipulator>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_ptru>" "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_mapping>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_navigator>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_robot_state_publisher>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_station>")

add_executable(mavi_drive src/drive_main.cpp)
target_compile_options(mavi_drive PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_drive PRIVATE mavi_runtime mavi_cli)

add_executable(mavi_arm src/arm_main.cpp)
target_compile_options(mavi_arm PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_arm PRIVATE mavi_runtime mavi_msgs mavi_cli)

add_executable(mavi_head src/head_main.cpp)
target_compile_options(mavi_head PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_head PRIVATE mavi_runtime mavi_msgs mavi_ptru_core mavi_cli)

add_executable(mavi_goal src/goal_main.cpp)
target_compile_options(mavi_goal PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_goal PRIVATE mavi_runtime mavi_msgs mavi_cli)

add_executable(mavi_estop src/estop_main.cpp)
target_compile_options(mavi_estop PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_estop PRIVATE mavi_runtime mavi_msgs mavi_cli)
