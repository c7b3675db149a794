#pragma once
// Control tables of the devices on MAVI's bus: where each item lives, its size, who may write it,
// its range, and which other item limits it. The DCM reads and writes by these definitions; the
// simulated bus answers by them, so both sides agree on every address by construction.
//
// MX-106(2.0): ROBOTIS e-Manual, "MX-106T/R(2.0)" control table. Units: position 0.088°/pulse
// (4096 per turn), velocity 0.229 rpm, current 3.36 mA, voltage 0.1 V, temperature 1 °C,
// return delay 2 µs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mavi::dcm {

struct ControlItem {
  std::string name;
  std::uint16_t address;
  std::uint8_t size;  // 1, 2 or 4 bytes, little endian
  bool writable;      // false: read only
  bool eeprom;        // EEPROM items are writable only with torque off
  bool is_signed;
  std::int64_t min;  // range of a write (data range error outside)
  std::int64_t max;
  std::int64_t initial;  // value after power-up / factory reset
};

// A goal bounded at run time by a limit item (data limit error beyond it): |goal| <= limit, or
// lower <= goal <= upper. `modes`: operating modes in which the bound applies (empty: all).
struct DynamicLimit {
  std::string item;
  std::string upper;
  std::string lower;  // empty: symmetric, [-upper, upper]
  std::vector<std::int64_t> modes;
};

struct DeviceModel {
  std::uint16_t model_number;
  std::string name;
  std::uint16_t table_size;
  std::vector<ControlItem> items;
  std::vector<DynamicLimit> limits;

  const ControlItem* find(const std::string& item_name) const;
  const ControlItem* at(std::uint16_t address) const;  // the item starting at `address`
};

const DeviceModel& mx106();

// MAVI's sensor modules: small boards on the same bus that speak Protocol 2.0 with control tables
// of their own (documented in components/dcm/SENSOR_MODULES.md). Model numbers are ours, chosen
// outside ROBOTIS's range of servo models.
const DeviceModel& imu_module();         // BNO055 fusion outputs, 100 Hz
const DeviceModel& ultrasonic_module();  // one range finder
const DeviceModel& force_module();       // force sensing in the joints and wheels

// Every model above, by name ("MX-106(2.0)", "MAVI-IMU", ...); nullptr if unknown.
const DeviceModel* find_model(const std::string& name);
std::vector<std::string> model_names();

// Well-known addresses of the MX-106(2.0) table, for code that speaks to the servos.
namespace mx106_address {
inline constexpr std::uint16_t kModelNumber = 0;
inline constexpr std::uint16_t kId = 7;
inline constexpr std::uint16_t kBaudRate = 8;
inline constexpr std::uint16_t kReturnDelayTime = 9;
inline constexpr std::uint16_t kOperatingMode = 11;
inline constexpr std::uint16_t kTorqueEnable = 64;
inline constexpr std::uint16_t kStatusReturnLevel = 68;
inline constexpr std::uint16_t kRegisteredInstruction = 69;
inline constexpr std::uint16_t kHardwareErrorStatus = 70;
inline constexpr std::uint16_t kBusWatchdog = 98;
inline constexpr std::uint16_t kGoalCurrent = 102;
inline constexpr std::uint16_t kGoalVelocity = 104;
inline constexpr std::uint16_t kProfileAcceleration = 108;
inline constexpr std::uint16_t kProfileVelocity = 112;
inline constexpr std::uint16_t kGoalPosition = 116;
inline constexpr std::uint16_t kPresentCurrent = 126;
inline constexpr std::uint16_t kPresentVelocity = 128;
inline constexpr std::uint16_t kPresentPosition = 132;
inline constexpr std::uint16_t kPresentInputVoltage = 144;
inline constexpr std::uint16_t kPresentTemperature = 146;
}  // namespace mx106_address

}  // namespace mavi::dcm
