#pragma once
// What the DCM puts on the bus in one cycle, and what that costs in line time.
//
// One cycle (never one packet per device):
//   1. Sync Write goal velocity (104, 4 bytes) to the servos in velocity mode;
//   2. Sync Write goal position (116, 4 bytes) to the servos in a position mode (position,
//      extended position and current-based position share this goal register, so they form one
//      group: one packet instead of three, 28 bytes of headers saved every cycle);
//   3. Sync Read present current, velocity and position (126..135, 10 bytes) of every servo;
//   4. Bulk Read of the sensor modules: the IMUs and the force module every cycle, the ultrasonic
//      modules a few per cycle in turn (they measure at 25 Hz, so reading each one every fourth
//      cycle loses no sample), plus voltage and temperature (144..146) of one servo in turn.
// Only the devices that are present are in the lists; goals go only to servos with torque on.
//
// Bus time of a cycle: every byte takes 10 bits (8N1) at the baud rate, in both directions, and
// each reply waits its device's Return Delay Time (2 µs units) after the packet before it.
#include <chrono>
#include <cstdint>
#include <vector>

#include "mavi/dcm/bus_layout.hpp"
#include "mavi/dcm/packet.hpp"

namespace mavi::dcm {

// The register spans the cycle reads.
namespace cycle_span {
inline constexpr std::uint16_t kServoStateAddress = 126;  // present current, velocity, position
inline constexpr std::uint16_t kServoStateLength = 10;
inline constexpr std::uint16_t kServoHealthAddress = 144;  // present input voltage, temperature
inline constexpr std::uint16_t kServoHealthLength = 3;
inline constexpr std::uint16_t kModuleOutputAddress = 128;
std::uint16_t module_output_length(const DeviceModel& model);  // outputs and sample counter
}  // namespace cycle_span

struct CyclePlanOptions {
  std::size_t ultrasonic_per_cycle = 3;
  std::size_t servo_health_per_cycle = 1;
};

// The cycle for a given set of devices. Lists hold IDs in layout order.
struct CyclePlan {
  std::vector<std::uint8_t> velocity_servos;  // goal velocity group
  std::vector<std::uint8_t> position_servos;  // goal position group
  std::vector<std::uint8_t> state_servos;     // read every cycle
  std::vector<std::uint8_t> every_cycle_modules;
  std::vector<std::uint8_t> rotating_modules;  // ultrasonics, in turn
  CyclePlanOptions options;

  // The Bulk Read entries of cycle number `cycle` (the rotating part advances each cycle).
  std::vector<BulkReadEntry> bulk_entries(std::uint64_t cycle, const BusLayout& layout) const;
};

// `present`: IDs of the devices to include (a missing device costs a timeout every cycle).
CyclePlan make_cycle_plan(const BusLayout& layout, const std::vector<std::uint8_t>& present,
                          const CyclePlanOptions& options = {});

struct BusBudget {
  std::size_t bytes_to_devices = 0;
  std::size_t bytes_from_devices = 0;
  std::size_t replies = 0;
  std::chrono::nanoseconds return_delays{0};
  std::chrono::nanoseconds line_time{0};  // bytes × 10 bits / baud + return delays
  double utilization = 0;                 // line_time / period
};

// The worst cycle of the plan (the rotating part at its largest), with every servo's goals
// written and every device answering after `return_delay_units` × 2 µs.
BusBudget cycle_budget(const CyclePlan& plan, const BusLayout& layout, std::uint32_t baud,
                       std::uint8_t return_delay_units, std::chrono::nanoseconds period);

}  // namespace mavi::dcm
