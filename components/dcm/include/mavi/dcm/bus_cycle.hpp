#pragma once
// The DCM's work on the bus, without any middleware: start-up scan and configuration, the 100 Hz
// cycle of cycle_plan.hpp, torque, faults and recovery. The DCM component calls it from its timer
// and turns what it read into messages; tests and the benchmark call it directly.
//
// Start-up: ping every device of the layout; configure the ones that answer with the right model
// (torque off first, as EEPROM is writable only then): status return level 2, the return delay
// time (250 = 500 µs from the factory, which alone would cost 15 ms per cycle on MAVI's bus), the
// operating mode, the velocity limit and, in position mode, the position limits from the joint's
// limits (the robot description's, joint_limits.hpp); the profile velocity (the speed of a move)
// from the joint's velocity limit. Torque stays off until set_torque(true).
//
// Data: a device whose reply times out or fails its CRC has no data this cycle (fresh = false);
// its previous reading is never passed on as new. After `missing_after` consecutive timeouts it is
// missing: out of the cycle (a missing device would cost a timeout every cycle) and pinged once
// per `probe_period`. When it answers again with its settings intact (only the link had failed)
// it rejoins the cycle as it was, torque included; when it was reset (lost power, rebooted) it is
// configured again and rejoins with torque off until asked — a servo must not jump on its own.
// Torque on arms each servo's Bus Watchdog, so that a dead DCM stops the robot within 100 ms.
// A reply with the hardware alert bit (overload, overheating, ...) is a fault: that servo's torque
// goes off, its Hardware Error Status is read and reported; a wheel's fault stops every wheel.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavi/dcm/bus_layout.hpp"
#include "mavi/dcm/bus_master.hpp"
#include "mavi/dcm/cycle_plan.hpp"
#include "mavi/dcm/joint_goals.hpp"
#include "mavi/dcm/joint_limits.hpp"

namespace mavi::dcm {

struct BusCycleOptions {
  CyclePlanOptions plan;
  std::chrono::nanoseconds period = std::chrono::milliseconds(10);
  // How long to wait for a reply after the one before it (or after the instruction left the
  // line). A USB-TTL adapter adds its latency timer (FTDI: set it to 1 ms) to this.
  std::chrono::microseconds reply_timeout{1500};
  std::uint8_t return_delay_units = 0;  // written to every device, 2 µs each
  int missing_after = 10;               // consecutive timeouts (the state read and the health read)
  // Tries of an instruction outside the cycle (start-up, probes, torque) whose reply was lost or
  // corrupted; the cycle itself never repeats (the next cycle reads again, 10 ms later).
  int attempts = 3;
  std::chrono::nanoseconds probe_period = std::chrono::seconds(1);
  std::chrono::nanoseconds command_timeout = std::chrono::milliseconds(200);  // wheel watchdog
  // The servos' own Bus Watchdog, armed with torque: a servo that hears nothing from the DCM for
  // this long (the process died, the adapter was pulled) stops where it is. 20 ms steps; 0: off.
  std::chrono::milliseconds bus_watchdog = std::chrono::milliseconds(100);
};

struct DeviceStatus {
  enum class State : std::uint8_t { kOk, kMissing, kWrongModel, kFault, kMisconfigured };
  const DeviceSpec* spec = nullptr;
  State state = State::kMissing;
  bool fresh = false;              // new data in the last cycle
  std::vector<std::uint8_t> data;  // that data: servo state (126..135) or module outputs (128..)
  bool torque_on = false;
  std::uint64_t timeouts = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t error_replies = 0;  // status packets with an error number
  ErrorNumber last_error = ErrorNumber::kNone;
  std::uint8_t hardware_error = 0;  // Hardware Error Status bits, once a fault was read
  int consecutive_timeouts = 0;
  std::optional<double> voltage_v;  // servos: read in turn, one per cycle
  std::optional<double> temperature_c;
  std::chrono::nanoseconds health_read_at{0};
  std::string problem;                     // what is wrong, in words; empty when all is well
  std::chrono::nanoseconds next_probe{0};  // missing devices: when to ping again
  // Missing devices: what the last probe found. A verdict is acted on when two probes in a row
  // find it: on a bus that is losing replies a late one can answer the wrong question once.
  enum class Verdict : std::uint8_t { kNone, kAnotherModel, kReset };
  Verdict probe_verdict = Verdict::kNone;
};

const char* to_string(DeviceStatus::State state);

struct CycleReport {
  std::chrono::nanoseconds duration{0};  // wall time of the cycle's bus work
  std::size_t bytes_to_devices = 0;
  std::size_t bytes_from_devices = 0;
  std::size_t replies = 0;
  std::chrono::nanoseconds line_time{0};  // bytes × 10 bits / baud + return delays
  double utilization = 0;                 // line_time / period
  std::vector<std::string> events;        // device lost, recovered, faults, watchdog (to log)
};

class BusCycle {
 public:
  // `limits`: of every servo's joint (joint_limits()); std::invalid_argument if one is missing.
  BusCycle(BusMaster& master, const BusLayout& layout, const JointLimitsByName& limits,
           BusCycleOptions options = {});

  // Scans and configures; the report lists the events (missing devices, wrong models, ...).
  CycleReport start(std::chrono::nanoseconds now);
  CycleReport run_cycle(std::chrono::nanoseconds now);

  // Torque on: each servo's goal is first set to where it is (read now), so nothing moves until
  // commanded. Returns a line per servo that could not be switched. A port that refuses the
  // write throws serial::SerialError, and each DeviceStatus::torque_on stays as the servo is
  // known to be (those switched before the failure are on; off: none is marked off).
  std::vector<std::string> set_torque(bool on);
  bool torque_requested() const { return torque_requested_; }
  // Every wheel (velocity-mode servo) is there with its torque on. While one is not (missing, in
  // fault, or without torque), every wheel's goal is zero: the base must not drive on three
  // wheels. True for a layout without wheels.
  bool wheels_driven() const;

  JointGoals& goals() { return goals_; }
  const std::vector<DeviceStatus>& devices() const { return devices_; }
  const DeviceStatus* device(std::uint8_t id) const;
  const CyclePlan& plan() const { return plan_; }
  // The worst cycle of the full layout (every device present), for the start-up check.
  const BusBudget& full_layout_budget() const { return full_budget_; }
  std::uint64_t cycles() const { return cycles_; }
  const BusMaster::Stats& master_stats() const { return master_.stats(); }

 private:
  DeviceStatus* status_of(std::uint8_t id);
  std::optional<Status> transact_one(const Packet& packet, std::uint8_t id);
  // Writes one item by name; false (and the device's problem set) if the device did not accept it.
  bool write_item(DeviceStatus& d, const char* item, std::int64_t value);
  bool configure(DeviceStatus& d);
  // Torque on, holding where it is (a wheel: zero speed); empty, or why the torque stays off.
  std::string hold_with_torque(DeviceStatus& d);
  // A missing device that answers again: what it still holds. kKept: its configuration and torque
  // as requested (only the link had failed); kReset: factory settings, or torque it should not
  // have; kNoAnswer: a read of the check got no reply, which tells neither.
  enum class Settings { kKept, kReset, kNoAnswer };
  Settings check_settings(DeviceStatus& d);
  void rebuild_plan();
  // After a stall longer than the Bus Watchdog the servos have stopped and refuse goals: clear and
  // arm their watchdogs again, so that the next goals are taken.
  void rearm_bus_watchdogs(CycleReport& report, std::chrono::nanoseconds stalled);
  std::int64_t bus_watchdog_units() const;
  void write_goals();
  void read_servo_states(CycleReport& report);
  void read_modules(std::chrono::nanoseconds now, CycleReport& report);
  void probe_missing(std::chrono::nanoseconds now, CycleReport& report);
  // The reply (or its absence) of one device in a read of the cycle; true if it brought data.
  bool take_reply(DeviceStatus& d, const std::optional<Status>& reply, ReplyFault why_none,
                  CycleReport& report);
  void fault(DeviceStatus& d, CycleReport& report);

  BusMaster& master_;
  const BusLayout& layout_;
  const BusCycleOptions options_;
  JointGoals goals_;
  std::vector<DeviceStatus> devices_;
  CyclePlan plan_;
  BusBudget full_budget_;
  std::uint64_t cycles_ = 0;
  std::optional<std::chrono::nanoseconds> last_cycle_;
  std::size_t probe_next_ = 0;
  std::chrono::nanoseconds last_probe_{0};
  bool torque_requested_ = false;
};

}  // namespace mavi::dcm
