#pragma once
// The emergency stop: one latched topic, `estop` (std_msgs/Bool, reliable, transient local, depth
// 1), published by the operator's station (a button, the Space key) and by mavi_estop, and obeyed
// on the robot by mavi::Locomotion (the base ramps to rest at its emergency deceleration and
// holds), mavi::Manipulator (the arm holds where it is, its goal aborted), mavi::Ptru (the head
// holds) and mavi::Navigator (its goal cancelled). Declared here, in the layer every component and
// tool links, so that the name and QoS of every endpoint agree (a launch file may still override
// the QoS per topic, as for any topic).
//
// true engages it, false releases it, and nothing else releases it: no timeout, no lost link, no
// writer that goes away (a reader keeps the last value it received). Transient local: a component
// that starts while the stop is engaged gets `true` from the publisher's history when it matches.
//
// Never published: not engaged. The robot must run without a station (a test, mavi_drive from a
// shell, the robot's share of a launch alone), and a station that is gone is already covered: base
// commands time out (0.2 s for teleop) and so does the arm's teleoperation, so the base and a
// teleoperated arm stop by themselves. An engaged default would make each of those wait for
// someone to publish false. A publisher must therefore never publish a default of its own at
// start-up: a restarted station that published false would release a stop the operator engaged
// before.
#include <string>
#include <utility>

#include "mavi/runtime/port.hpp"
#include "mavi/runtime/qos.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace mavi {

inline constexpr const char* kEmergencyStopTopic = "estop";

inline Qos emergency_stop_qos() { return Qos::latched(1); }

// The port of a component that obeys it; `what`: what engaging it does there (describe() shows it).
inline Port<std_msgs::msg::Bool> obeys_emergency_stop(std::string what) {
  return subscribes<std_msgs::msg::Bool>(kEmergencyStopTopic, emergency_stop_qos(), "on change",
                                         std::move(what));
}

// The port of whoever engages and releases it (the station, mavi_estop).
inline Port<std_msgs::msg::Bool> commands_emergency_stop(std::string what) {
  return publishes<std_msgs::msg::Bool>(kEmergencyStopTopic, emergency_stop_qos(), "on change",
                                        std::move(what));
}

}  // namespace mavi
