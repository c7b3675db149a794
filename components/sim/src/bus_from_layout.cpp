#include "mavi/sim/bus_from_layout.hpp"

#include <stdexcept>

#include "mavi/dcm/bus_layout.hpp"
#include "mavi/dcm/joint_conversion.hpp"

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

BusDevices bus_devices(const std::string& layout_file) {
  const dcm::BusLayout layout = dcm::load_bus_layout(layout_file);
  BusDevices out;
  for (const auto& spec : layout.devices) {
    if (!spec.is_servo()) {
      out.sensors[spec.role] = spec.id;
      continue;
    }
    // The DCM's own conversion, read only (no limits: the world clamps nothing).
    const dcm::JointConversion c(spec, dcm::JointLimits{});
    out.servos[spec.role] = ServoOnBus{spec.id, c.position(0), c.position(1) - c.position(0),
                                       c.velocity(1), spec.direction};
  }
  return out;
}

}  // namespace mavi::sim
