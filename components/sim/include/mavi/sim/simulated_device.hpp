#pragma once
// One Dynamixel Protocol 2.0 device as the bus sees it: a control table in memory and the rules a
// real device applies to instructions, with the error numbers it would answer.
//
//  - Writes: unknown address or a span not made of whole items -> data length error (5)... see
//    write_error() for the exact order of checks; read-only item -> access error (7); EEPROM item
//    with torque on -> access error (7); value outside the item's range -> data range error (4);
//    goal beyond its run-time limit (e.g. |goal velocity| > velocity limit) -> data limit error
//    (6).
//  - Status Return Level: 0 answers Ping only, 1 Ping and Read, 2 everything (broadcast excepted).
//  - Reg Write stores the write and sets Registered Instruction; Action performs it. Action with
//    nothing registered -> instruction error (2). Unknown instruction -> instruction error (2).
//  - Factory Reset (0xFF all, 0x01 all but ID, 0x02 all but ID and baud) and Reboot restore the
//    table; the reply comes first, from the ID the device had.
//  - Bus Watchdog: see check_bus_watchdog().
// The dynamics (present position moving towards the goal, and so on) are not here: a servo model
// reads the goals from memory and writes the present values with set_value().
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mavi/dcm/control_table.hpp"
#include "mavi/dcm/packet.hpp"

namespace mavi::sim {

class SimulatedDevice {
 public:
  SimulatedDevice(const dcm::DeviceModel& model, std::uint8_t id);

  std::uint8_t id() const;
  const dcm::DeviceModel& model() const { return *model_; }
  std::int64_t value(const std::string& item) const;
  void set_value(const std::string& item, std::int64_t v);  // no checks: for the device's own state

  // The reply to an instruction addressed to this device (its ID or broadcast), if it sends one.
  std::optional<dcm::Packet> handle(const dcm::Packet& instruction);
  // The status packet carrying [address, address + length) of the table, or the error.
  dcm::Packet read_reply(std::uint16_t address, std::uint16_t length) const;
  // Applies a write (as Write, Sync Write and Bulk Write do); returns the error number.
  dcm::ErrorNumber write(std::uint16_t address, std::span<const std::uint8_t> data);

  // The answer to a frame addressed to this device whose CRC did not match (if it answers).
  std::optional<dcm::Packet> crc_error_reply() const;

  void raise_hardware_error(std::uint8_t bits);  // sets Hardware Error Status, alert bit in replies

  // Bus Watchdog (servos): with torque on and Bus Watchdog = N > 0, a device that no instruction
  // addressed for longer than N × 20 ms stops where it is and sets Bus Watchdog to -1; goal
  // writes then fail with a data range error until the master writes 0 to it.
  void check_bus_watchdog(std::chrono::nanoseconds silent);
  bool bus_watchdog_fired() const;

 private:
  dcm::ErrorNumber write_error(std::uint16_t address, std::span<const std::uint8_t> data) const;
  std::uint8_t error_byte(dcm::ErrorNumber e) const;
  dcm::Packet status(dcm::ErrorNumber e, std::span<const std::uint8_t> data = {}) const;
  void reset(std::uint8_t option);
  std::int64_t decode(const dcm::ControlItem& item) const;
  void encode(const dcm::ControlItem& item, std::int64_t v);

  const dcm::DeviceModel* model_;  // a pointer, not a reference: devices are movable and assignable
  std::vector<std::uint8_t> memory_;
  std::optional<std::pair<std::uint16_t, std::vector<std::uint8_t>>> registered_;
};

}  // namespace mavi::sim
