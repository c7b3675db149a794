#pragma once
// mavi::Dcm — the Device Communication Manager component: the only code that touches MAVI's bus.
//
// A thin adapter around mavi::dcm::BusCycle (bus_cycle.hpp): it opens the serial port named by
// `port` (the robot's USB-TTL adapter, or the simulated bus's pty link), runs the bus cycle on a
// timer at `rate_hz`, and turns what it read into messages and what it receives into goals.
// The bus layout (`bus_file`) says which device drives what; the robot description (`urdf_file`)
// gives the joints' limits, and must have every servo's joint; the layout must drive every wheel
// of the description's Mecanum base with a velocity-mode servo, as the DCM alone keeps the base
// from driving on three (joint_limits.hpp): checked at construction, before anything starts.
//
// Publishes  joint_states         sensor_msgs/JointState  every cycle: the joints with fresh data
//                                 (position rad|m, velocity rad/s|m/s, effort = motor current A)
//            imu/body, imu/head   sensor_msgs/Imu         each new module sample (100 Hz)
//            range/ultrasonic_<n> sensor_msgs/Range       each new measurement (25 Hz per sensor)
//            dcm/forces           mavi_msgs/ForceReadings each new sample
//            dcm/torque_enabled   std_msgs/Bool           latched: torque as the bus took it
//            dcm/wheels_driven    std_msgs/Bool           latched: every wheel there, torque on
//            diagnostics          diagnostic_msgs/DiagnosticArray  one status per device, 1 Hz
// Subscribes joint_commands       mavi_msgs/JointCommand  goals by joint name (joint_goals.hpp)
//            dcm/torque           std_msgs/Bool           torque on (holding where it is) / off
//
// The topics are declared once, as ports in dcm_component.cpp: describe() lists the same ports.
//
// Torque is the DCM's alone (no controller switches it): on after start-up with
// torque_on_start, else off until the operator asks on dcm/torque; what was last asked holds
// across a bus that goes and comes back. dcm/torque_enabled says what the bus took: a change the
// bus refused (the write failed) is logged as an error, and the state the servos are known to be
// in is published instead (on while any servo holds).
#include <memory>
#include <optional>
#include <string>

#include "diagnostic_msgs/msg/DiagnosticArray.hpp"
#include "mavi/dcm/bus_cycle.hpp"
#include "mavi/dcm/bus_layout.hpp"
#include "mavi/dcm/bus_master.hpp"
#include "mavi/dcm/joint_conversion.hpp"
#include "mavi/dcm/joint_limits.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/latency_stats.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/serial/serial_port.hpp"
#include "mavi_msgs/msg/ForceReadings.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "sensor_msgs/msg/Imu.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "sensor_msgs/msg/Range.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace mavi::dcm {

class DcmComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit DcmComponent(ComponentContext& context);
  ~DcmComponent() override;

  void on_start() override;
  void on_stop() override;

 private:
  struct Connection;  // the port, its master and the bus cycle: rebuilt when the port comes back
  bool connect();
  void cycle();
  void publish_readings(Time now);
  void publish_device_diagnostics(Time now);
  void update_component_diagnostics();
  void on_command(const mavi_msgs::msg::JointCommand& command);
  void on_torque(bool on);
  bool servo_torque_on() const;  // any servo of the connected bus known to hold with torque on
  void publish_torque_enabled(bool on);
  void log_events(const std::vector<std::string>& events, bool as_error);

  BusLayout layout_;
  JointLimitsByName limits_;
  BusCycleOptions options_;
  std::string port_path_;
  bool torque_on_start_;
  std::unique_ptr<Connection> connection_;
  Time next_connect_attempt_{};
  std::optional<Time> silent_since_;  // since when no device answered
  bool reported_port_problem_ = false;
  bool reported_dropped_commands_ = false;
  bool torque_wanted_;  // torque_on_start, then as last asked on dcm/torque: applied on (re)connect
  double utilization_sum_ = 0;
  double utilization_max_ = 0;
  std::uint64_t cycles_ = 0;
  std::uint64_t rejected_commands_ = 0;
  LatencyStats cycle_durations_{1 << 16};  // wall time of each cycle: bus work and publishing
  std::optional<std::chrono::steady_clock::time_point> first_cycle_, last_cycle_;
  Time next_device_diagnostics_{};
  std::vector<std::optional<std::uint16_t>> last_counter_;  // per device: the sample last published
  std::vector<std::optional<JointConversion>> conversions_;  // per device: servos only
  std::vector<int> range_index_;                             // per device: ultrasonic n, else -1
  double ultrasonic_fov_ = 0, ultrasonic_min_ = 0, ultrasonic_max_ = 0;

  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joint_states_;
  std::shared_ptr<Publisher<sensor_msgs::msg::Imu>> body_imu_;
  std::shared_ptr<Publisher<sensor_msgs::msg::Imu>> head_imu_;
  std::vector<std::shared_ptr<Publisher<sensor_msgs::msg::Range>>> ranges_;  // by ultrasonic index
  std::shared_ptr<Publisher<mavi_msgs::msg::ForceReadings>> forces_;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> torque_state_;
  std::optional<bool> torque_enabled_published_;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> wheels_driven_;
  std::optional<bool> wheels_driven_published_;
  bool wheels_lost_ = false;  // driven once, then not
  void publish_wheels_driven(bool driven);
  std::shared_ptr<Publisher<diagnostic_msgs::msg::DiagnosticArray>> diagnostics_;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> commands_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> torque_commands_;
  std::shared_ptr<Timer> timer_;
};

}  // namespace mavi::dcm
