#include "mavi/sim/bus_from_layout.hpp"

#include <stdexcept>

#include "mavi/dcm/bus_layout.hpp"

namespace mavi::sim {

SimulatedBus make_simulated_bus(const std::string& layout_file, const BusFaultsAtStart& faults,
                                std::uint32_t* baud) {
  const dcm::BusLayout layout = dcm::load_bus_layout(layout_file);
  if (baud) *baud = layout.baud;
  SimulatedBus bus;
  for (const auto& spec : layout.devices) {
    SimulatedDevice device(*spec.model, spec.id);
    if (spec.mode) device.set_value("operating_mode", static_cast<std::int64_t>(*spec.mode));
    bus.add(std::move(device));
  }
  for (std::uint8_t id : faults.removed) {
    if (!bus.device(id))
      throw std::invalid_argument("remove " + std::to_string(id) + ": no such device in " +
                                  layout_file);
    bus.remove(id);
  }
  for (auto [id, bits] : faults.hardware_errors) {
    SimulatedDevice* device = bus.device(id);
    if (!device)
      throw std::invalid_argument("hardware error for " + std::to_string(id) +
                                  ": no such device in " + layout_file);
    if (bits == 0)
      throw std::invalid_argument("hardware error for " + std::to_string(id) + ": no error bits");
    device->raise_hardware_error(bits);
  }
  return bus;
}

}  // namespace mavi::sim
