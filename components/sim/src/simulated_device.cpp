#include "mavi/sim/simulated_device.hpp"

#include <algorithm>
#include <stdexcept>

namespace mavi::sim {

using dcm::ErrorNumber;
using dcm::Instruction;
using dcm::Packet;
namespace addr = dcm::mx106_address;

SimulatedDevice::SimulatedDevice(const dcm::DeviceModel& model, std::uint8_t id)
    : model_(&model), memory_(model.table_size, 0) {
  reset(0xFF);
  set_value("id", id);
}

std::uint8_t SimulatedDevice::id() const { return memory_[addr::kId]; }

std::int64_t SimulatedDevice::decode(const dcm::ControlItem& item) const {
  std::uint64_t raw = 0;
  for (int i = 0; i < item.size; ++i)
    raw |= static_cast<std::uint64_t>(memory_[item.address + i]) << (8 * i);
  if (item.is_signed && item.size < 8 && (raw >> (8 * item.size - 1)) & 1) {
    raw |= ~0ull << (8 * item.size);  // sign-extend
  }
  return static_cast<std::int64_t>(raw);
}

void SimulatedDevice::encode(const dcm::ControlItem& item, std::int64_t v) {
  for (int i = 0; i < item.size; ++i)
    memory_[item.address + i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i));
}

std::int64_t SimulatedDevice::value(const std::string& item) const {
  const auto* i = model_->find(item);
  if (!i) throw std::invalid_argument(model_->name + " has no item '" + item + "'");
  return decode(*i);
}

void SimulatedDevice::set_value(const std::string& item, std::int64_t v) {
  const auto* i = model_->find(item);
  if (!i) throw std::invalid_argument(model_->name + " has no item '" + item + "'");
  encode(*i, v);
}

void SimulatedDevice::reset(std::uint8_t option) {
  const std::uint8_t keep_id = memory_[addr::kId];
  const std::uint8_t keep_baud = memory_[addr::kBaudRate];
  for (const auto& item : model_->items) encode(item, item.initial);
  if (option == 0x01 || option == 0x02) memory_[addr::kId] = keep_id;
  if (option == 0x02) memory_[addr::kBaudRate] = keep_baud;
}

std::optional<Packet> SimulatedDevice::crc_error_reply() const {
  if (memory_[addr::kStatusReturnLevel] < 2) return std::nullopt;
  return status(ErrorNumber::kCrc);
}

bool SimulatedDevice::bus_watchdog_fired() const {
  return model_->find("bus_watchdog") && value("bus_watchdog") == -1;
}

void SimulatedDevice::check_bus_watchdog(std::chrono::nanoseconds silent) {
  if (!model_->find("bus_watchdog")) return;
  const std::int64_t units = value("bus_watchdog");
  if (units <= 0 || value("torque_enable") == 0) return;
  if (silent <= std::chrono::milliseconds(20) * units) return;
  // The servo stops where it is, whatever its mode, and says so in Bus Watchdog.
  set_value("goal_velocity", 0);
  set_value("goal_pwm", 0);
  set_value("goal_position", value("present_position"));
  if (value("operating_mode") == 0) set_value("goal_current", 0);
  set_value("bus_watchdog", -1);
}

void SimulatedDevice::raise_hardware_error(std::uint8_t bits) {
  memory_[addr::kHardwareErrorStatus] |= bits;
  // A real MX-106 switches its torque off on the shutdown conditions.
  if (memory_[addr::kHardwareErrorStatus] & memory_[63]) memory_[addr::kTorqueEnable] = 0;
}

std::uint8_t SimulatedDevice::error_byte(ErrorNumber e) const {
  const bool alert = memory_[addr::kHardwareErrorStatus] != 0;
  return static_cast<std::uint8_t>(static_cast<std::uint8_t>(e) |
                                   (alert ? dcm::kHardwareAlertBit : 0));
}

Packet SimulatedDevice::status(ErrorNumber e, std::span<const std::uint8_t> data) const {
  return dcm::make_status(id(), error_byte(e), data);
}

Packet SimulatedDevice::read_reply(std::uint16_t address, std::uint16_t length) const {
  if (length == 0 || static_cast<std::size_t>(address) + length > memory_.size()) {
    return status(ErrorNumber::kDataRange);
  }
  return status(ErrorNumber::kNone, std::span(memory_.data() + address, length));
}

ErrorNumber SimulatedDevice::write_error(std::uint16_t address,
                                         std::span<const std::uint8_t> data) const {
  if (data.empty()) return ErrorNumber::kDataLength;
  const std::size_t end = static_cast<std::size_t>(address) + data.size();
  if (end > memory_.size()) return ErrorNumber::kAccess;
  const bool torque_on = memory_[addr::kTorqueEnable] != 0;
  for (std::size_t pos = address; pos < end;) {
    const dcm::ControlItem* item = model_->at(static_cast<std::uint16_t>(pos));
    if (!item) {
      // Inside an item (a partial write) or a reserved gap.
      for (const auto& i : model_->items) {
        if (pos > i.address && pos < static_cast<std::size_t>(i.address) + i.size)
          return ErrorNumber::kDataLength;
      }
      return ErrorNumber::kAccess;
    }
    if (pos + item->size > end) return ErrorNumber::kDataLength;
    if (!item->writable) return ErrorNumber::kAccess;
    if (item->eeprom && torque_on) return ErrorNumber::kAccess;
    std::uint64_t raw = 0;
    // Items of a write lie wholly inside `data` (checked above), so the value is read from there.
    for (int b = 0; b < item->size; ++b)
      raw |= static_cast<std::uint64_t>(data[pos - address + b]) << (8 * b);
    std::int64_t v = static_cast<std::int64_t>(raw);
    if (item->is_signed && (raw >> (8 * item->size - 1)) & 1)
      v = static_cast<std::int64_t>(raw | (~0ull << (8 * item->size)));
    if (v < item->min || v > item->max) return ErrorNumber::kDataRange;
    // After the Bus Watchdog fired, goals are refused until the master clears it (writes 0).
    if (item->name.rfind("goal_", 0) == 0 && bus_watchdog_fired()) return ErrorNumber::kDataRange;
    for (const auto& limit : model_->limits) {
      if (limit.item != item->name) continue;
      const std::int64_t mode = decode(*model_->find("operating_mode"));
      if (!limit.modes.empty() &&
          std::find(limit.modes.begin(), limit.modes.end(), mode) == limit.modes.end())
        continue;
      const std::int64_t upper = decode(*model_->find(limit.upper));
      const std::int64_t lower = limit.lower.empty() ? -upper : decode(*model_->find(limit.lower));
      if (v < lower || v > upper) return ErrorNumber::kDataLimit;
    }
    pos += item->size;
  }
  return ErrorNumber::kNone;
}

ErrorNumber SimulatedDevice::write(std::uint16_t address, std::span<const std::uint8_t> data) {
  const ErrorNumber e = write_error(address, data);
  if (e == ErrorNumber::kNone) std::copy(data.begin(), data.end(), memory_.begin() + address);
  return e;
}

std::optional<Packet> SimulatedDevice::handle(const Packet& p) {
  const bool broadcast = p.id == dcm::kBroadcastId;
  if (!broadcast && p.id != id()) return std::nullopt;
  const auto instruction = static_cast<Instruction>(p.instruction);
  const std::uint8_t level = memory_[addr::kStatusReturnLevel];
  auto reply = [&](Packet status_packet) -> std::optional<Packet> {
    const bool answers = instruction == Instruction::kPing || level >= 2 ||
                         (level == 1 && instruction == Instruction::kRead);
    if (broadcast && instruction != Instruction::kPing) return std::nullopt;
    if (!answers) return std::nullopt;
    return status_packet;
  };
  const auto& params = p.params;
  switch (instruction) {
    case Instruction::kPing: {
      const std::uint8_t data[] = {memory_[0], memory_[1], memory_[6]};
      return reply(status(ErrorNumber::kNone, data));
    }
    case Instruction::kRead: {
      if (params.size() != 4) return reply(status(ErrorNumber::kDataLength));
      return reply(read_reply(static_cast<std::uint16_t>(dcm::get_le(params, 0, 2)),
                              static_cast<std::uint16_t>(dcm::get_le(params, 2, 2))));
    }
    case Instruction::kWrite: {
      if (params.size() < 3) return reply(status(ErrorNumber::kDataLength));
      const auto a = static_cast<std::uint16_t>(dcm::get_le(params, 0, 2));
      return reply(status(write(a, std::span(params).subspan(2))));
    }
    case Instruction::kRegWrite: {
      if (params.size() < 3) return reply(status(ErrorNumber::kDataLength));
      const auto a = static_cast<std::uint16_t>(dcm::get_le(params, 0, 2));
      const auto data = std::span(params).subspan(2);
      const ErrorNumber e = write_error(a, data);
      if (e == ErrorNumber::kNone) {
        registered_.emplace(a, std::vector<std::uint8_t>(data.begin(), data.end()));
        memory_[addr::kRegisteredInstruction] = 1;
      }
      return reply(status(e));
    }
    case Instruction::kAction: {
      if (!registered_) return reply(status(ErrorNumber::kInstruction));
      const ErrorNumber e = write(registered_->first, registered_->second);
      registered_.reset();
      memory_[addr::kRegisteredInstruction] = 0;
      return reply(status(e));
    }
    case Instruction::kFactoryReset: {
      if (params.size() != 1) return reply(status(ErrorNumber::kDataLength));
      if (params[0] != 0xFF && params[0] != 0x01 && params[0] != 0x02)
        return reply(status(ErrorNumber::kDataRange));
      if (memory_[addr::kTorqueEnable]) return reply(status(ErrorNumber::kAccess));
      auto answer = reply(status(ErrorNumber::kNone));  // sent from the ID it had
      reset(params[0]);
      return answer;
    }
    case Instruction::kReboot: {
      auto answer = reply(status(ErrorNumber::kNone));
      // RAM back to its initial values; EEPROM kept.
      for (const auto& item : model_->items) {
        if (!item.eeprom) encode(item, item.initial);
      }
      registered_.reset();
      return answer;
    }
    case Instruction::kClear: {
      const std::vector<std::uint8_t> key = {0x01, 0x44, 0x58, 0x4C, 0x22};
      if (params != key) return reply(status(ErrorNumber::kDataRange));
      if (decode(*model_->find("present_velocity")) != 0)
        return reply(status(ErrorNumber::kResultFail));
      set_value("present_position", value("present_position") % 4096);
      return reply(status(ErrorNumber::kNone));
    }
    case Instruction::kStatus:
      return std::nullopt;  // another device's reply
    default:
      // Sync and bulk instructions are the bus's to split; anything else is unknown here.
      if (instruction == Instruction::kSyncRead || instruction == Instruction::kSyncWrite ||
          instruction == Instruction::kBulkRead || instruction == Instruction::kBulkWrite) {
        return std::nullopt;
      }
      return reply(status(ErrorNumber::kInstruction));
  }
}

}  // namespace mavi::sim
