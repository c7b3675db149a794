#pragma once
// The SCHED_FIFO priorities of the tests that run the simulated robot or its bus in real time: the
// simulated devices (mavi::Simulator's bus thread) above the control executor (the DCM,
// locomotion), as params/sim.yaml and robot.yaml run them, and as on the robot, where each device
// has a processor of its own. Why the tests need them: on this shared 2-core machine any other
// load starves the DCM's 1.5 ms reply window, whole bursts of devices are taken for missing and the
// base stops for seconds at a time (seen in CI: 1993 late cycles of 24705, and the five-goal
// navigation test failed on no progress; with two busy loops beside it, it never passed the first
// door, and the square-odometry test ran out of its 120 s). Without the privilege this degrades to
// a warning.
namespace mavi::testing {

inline constexpr int kDevicePriority = 85;
inline constexpr int kControlPriority = 80;

}  // namespace mavi::testing
