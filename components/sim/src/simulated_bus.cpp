#include "mavi/sim/simulated_bus.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mavi::sim {

using dcm::Instruction;
using dcm::Packet;

void SimulatedBus::add(SimulatedDevice device) {
  if (this->device(device.id()))
    throw std::invalid_argument("two devices with ID " + std::to_string(device.id()));
  devices_.push_back(std::move(device));
  models_.emplace_back();
  modules_.emplace_back();
  silent_.emplace_back(0);
  loads_.push_back(0.0);
}

void SimulatedBus::set_load_current(std::uint8_t id, double amps) {
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (devices_[i].id() == id) loads_[i] = amps;
  }
}

std::optional<double> SimulatedBus::true_position(std::uint8_t id) const {
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (devices_[i].id() == id && &devices_[i].model() == &dcm::mx106()) {
      return models_[i].position_counts().value_or(
          static_cast<double>(devices_[i].value("present_position")));
    }
  }
  return std::nullopt;
}

void SimulatedBus::remove(std::uint8_t id) {
  for (std::size_t i = devices_.size(); i-- > 0;) {
    if (devices_[i].id() == id) {
      devices_.erase(devices_.begin() + static_cast<std::ptrdiff_t>(i));
      models_.erase(models_.begin() + static_cast<std::ptrdiff_t>(i));
      modules_.erase(modules_.begin() + static_cast<std::ptrdiff_t>(i));
      silent_.erase(silent_.begin() + static_cast<std::ptrdiff_t>(i));
      loads_.erase(loads_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
}

void SimulatedBus::step(std::chrono::nanoseconds dt) {
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    silent_[i] += dt;
    if (&devices_[i].model() == &dcm::mx106()) {
      devices_[i].check_bus_watchdog(silent_[i]);
      models_[i].step(devices_[i], dt, loads_[i]);
    } else {
      modules_[i].step(devices_[i], dt);
    }
  }
}

SimulatedDevice* SimulatedBus::device(std::uint8_t id) {
  for (auto& d : devices_) {
    if (d.id() == id) return &d;
  }
  return nullptr;
}

void SimulatedBus::heard(std::uint8_t id) {
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (id == dcm::kBroadcastId || devices_[i].id() == id) silent_[i] = std::chrono::nanoseconds(0);
  }
}

std::vector<Packet> SimulatedBus::handle(const Packet& p) {
  std::vector<Packet> replies;
  // Who this instruction speaks to, for the Bus Watchdog: the IDs listed by Sync and Bulk
  // instructions, else the addressed ID (broadcast: everyone).
  switch (static_cast<Instruction>(p.instruction)) {
    case Instruction::kSyncRead:
      for (std::size_t i = 4; i < p.params.size(); ++i) heard(p.params[i]);
      break;
    case Instruction::kBulkRead:
      for (std::size_t i = 0; i + 5 <= p.params.size(); i += 5) heard(p.params[i]);
      break;
    case Instruction::kSyncWrite: {
      const std::size_t length = p.params.size() >= 4 ? dcm::get_le(p.params, 2, 2) : 0;
      for (std::size_t i = 4; length > 0 && i + 1 + length <= p.params.size(); i += 1 + length)
        heard(p.params[i]);
      break;
    }
    case Instruction::kBulkWrite:
      for (std::size_t i = 0; i + 5 <= p.params.size();) {
        heard(p.params[i]);
        i += 5 + dcm::get_le(p.params, i + 3, 2);
      }
      break;
    default:
      heard(p.id);
  }
  const auto instruction = static_cast<Instruction>(p.instruction);
  const auto& params = p.params;
  auto answers_reads = [](SimulatedDevice& d) { return d.value("status_return_level") >= 1; };
  switch (instruction) {
    case Instruction::kSyncRead: {
      if (p.id != dcm::kBroadcastId || params.size() < 5) return replies;
      const auto address = static_cast<std::uint16_t>(dcm::get_le(params, 0, 2));
      const auto length = static_cast<std::uint16_t>(dcm::get_le(params, 2, 2));
      for (std::size_t i = 4; i < params.size(); ++i) {
        if (SimulatedDevice* d = device(params[i]); d && answers_reads(*d))
          replies.push_back(d->read_reply(address, length));
      }
      return replies;
    }
    case Instruction::kBulkRead: {
      if (p.id != dcm::kBroadcastId || params.empty() || params.size() % 5 != 0) return replies;
      for (std::size_t i = 0; i + 5 <= params.size(); i += 5) {
        SimulatedDevice* d = device(params[i]);
        if (!d || !answers_reads(*d)) continue;
        replies.push_back(d->read_reply(static_cast<std::uint16_t>(dcm::get_le(params, i + 1, 2)),
                                        static_cast<std::uint16_t>(dcm::get_le(params, i + 3, 2))));
      }
      return replies;
    }
    case Instruction::kSyncWrite: {
      if (p.id != dcm::kBroadcastId || params.size() < 4) return replies;
      const auto address = static_cast<std::uint16_t>(dcm::get_le(params, 0, 2));
      const std::size_t length = dcm::get_le(params, 2, 2);
      if (length == 0) return replies;
      for (std::size_t i = 4; i + 1 + length <= params.size(); i += 1 + length) {
        if (SimulatedDevice* d = device(params[i]))
          d->write(address, std::span(params).subspan(i + 1, length));
      }
      return replies;
    }
    case Instruction::kBulkWrite: {
      if (p.id != dcm::kBroadcastId) return replies;
      for (std::size_t i = 0; i + 5 <= params.size();) {
        const std::size_t length = dcm::get_le(params, i + 3, 2);
        if (i + 5 + length > params.size()) break;  // truncated entry: the rest is not trusted
        if (SimulatedDevice* d = device(params[i])) {
          d->write(static_cast<std::uint16_t>(dcm::get_le(params, i + 1, 2)),
                   std::span(params).subspan(i + 5, length));
        }
        i += 5 + length;
      }
      return replies;
    }
    default:
      break;
  }
  if (p.id == dcm::kBroadcastId) {
    for (auto& d : devices_) {
      if (auto r = d.handle(p)) replies.push_back(*r);
    }
    // Devices answer a broadcast ping in ascending ID (each waits for its predecessors).
    std::stable_sort(replies.begin(), replies.end(),
                     [](const Packet& a, const Packet& b) { return a.id < b.id; });
  } else {
    for (auto& d : devices_) {  // every device with that ID answers, as on a real bus
      if (d.id() == p.id) {
        if (auto r = d.handle(p)) replies.push_back(*r);
      }
    }
  }
  return replies;
}

}  // namespace mavi::sim
