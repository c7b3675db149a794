# The operator station in a browser (issue 19): Playwright (playwright-core from npm, pinned in
# package-lock.json, installed by scripts/install-deps.sh with `npm ci`) drives Debian's
# /usr/bin/chromium against the simulated robot, the stack and mavi::OperatorStation, all started by
# each test file (station_sim.yaml); mavi_station_probe reports the truth over DDS.

add_executable(mavi_station_probe station_probe.cpp)
target_compile_options(mavi_station_probe PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_station_probe PRIVATE mavi_runtime mavi_msgs mavi_manipulator_core
  mavi_robot_description mavi_cli)

# The page's own maths (components/station/web/js, the modules that touch no DOM), under node's
# test runner.
find_program(MAVI_NODE node REQUIRED)
add_test(NAME StationPage.Unit
         COMMAND ${MAVI_NODE} --test ${CMAKE_SOURCE_DIR}/components/station/test/web/)
set_tests_properties(StationPage.Unit PROPERTIES TIMEOUT 60)

# One ctest test per file; each file starts its own simulated robot, stack and station (shared by
# its cases), in a DDS domain of its own. RUN_SERIAL: nothing else runs beside them (they are real
# time, and so are the simulation tests), and the video rate is measured. Timeouts: a start is
# ~15 s, the navigation a minute.
set(_mavi_browser_tests page drive navigate arm estop)
set(_mavi_domain 170)
foreach(name IN LISTS _mavi_browser_tests)
  add_test(NAME Browser.${name}
           COMMAND ${MAVI_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.mjs)
  set_tests_properties(Browser.${name} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE PROCESSORS 2
    ENVIRONMENT "MAVI_BRINGUP=$<TARGET_FILE:mavi_bringup>;MAVI_PROBE=$<TARGET_FILE:mavi_station_probe>;MAVI_SOURCE_DIR=${CMAKE_SOURCE_DIR};MAVI_ARTIFACTS=${CMAKE_BINARY_DIR}/station_screenshots;MAVI_DOMAIN=${_mavi_domain}")
  math(EXPR _mavi_domain "${_mavi_domain} + 1")
endforeach()
