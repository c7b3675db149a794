#pragma once
// The simulated devices of a bus layout file: one per entry, by ID and model, servos set to the
// layout's operating mode (as a configured robot would power up), with devices taken away and
// hardware errors raised for fault injection. Shared by mavi_sim_bus and the Simulator component.
// And what the simulated body needs to reach them (bus_devices.hpp): the bus emulation is the one
// part of the simulator that reads the bus layout.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mavi/sim/bus_devices.hpp"
#include "mavi/sim/simulated_bus.hpp"

namespace mavi::sim {

struct BusFaultsAtStart {
  std::vector<std::uint8_t> removed;  // IDs that are not there
  std::vector<std::pair<std::uint8_t, std::uint8_t>>
      hardware_errors;  // ID, Hardware Error Status bits
};

// Throws std::invalid_argument (an ID that is not in the layout, zero bits) or
// mavi::dcm::BusLayoutError (the layout file).
SimulatedBus make_simulated_bus(const std::string& layout_file, const BusFaultsAtStart& faults,
                                std::uint32_t* baud);

// Every servo of the layout file by its joint, every sensor module by its role. Throws
// mavi::dcm::BusLayoutError (the layout file).
BusDevices bus_devices(const std::string& layout_file);

}  // namespace mavi::sim
