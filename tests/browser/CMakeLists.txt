# The operator station in a browser (issue 19): Playwright (playwright-core from npm, pinned in
# package-lock.json, installed by scripts/install-deps.sh with `npm ci`) drives Debian's
# /usr/bin/chromium against the simulated robot, the stack and mavi::OperatorStation, all started by
# each test file (station_sim.yaml); mavi_station_probe reports the truth over DDS.

add_executable(mavi_station_probe station_probe.cpp)
target_compile_options(mavi_station_probe PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_station_probe PRIVATE mavi_runtime mavi_msgs mavi_manipulator_core
  mavi_robot_description mavi_cli)
