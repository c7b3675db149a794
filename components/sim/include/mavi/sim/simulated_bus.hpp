#pragma once
// The devices of one bus and how an instruction reaches them: unicast to its ID, broadcast to all;
// Sync Read and Bulk Read split per device, whose replies follow in the order of the packet's ID
// list (each device sends after its predecessor, as on the real line); Sync Write and Bulk Write
// applied silently. A missing ID answers nothing, as a real absent servo. Devices are found by
// their current ID, so writing the ID item moves a device to its new address at once.
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "mavi/sim/sensor_module_model.hpp"
#include "mavi/sim/servo_model.hpp"
#include "mavi/sim/simulated_device.hpp"

namespace mavi::sim {

class SimulatedBus {
 public:
  void add(SimulatedDevice device);  // throws std::invalid_argument on a duplicate ID
  void remove(std::uint8_t id);
  SimulatedDevice* device(std::uint8_t id);  // by current ID

  // Every reply to `instruction`, in the order the devices put them on the line.
  std::vector<dcm::Packet> handle(const dcm::Packet& instruction);

  // Advances every servo's motion and every sensor module's sampling by dt (see servo_model.hpp
  // and sensor_module_model.hpp), and fires the Bus Watchdog of the servos nobody spoke to.
  void step(std::chrono::nanoseconds dt);
  // The current an external torque draws from servo `id` (a wall the wheels push against).
  void set_load_current(std::uint8_t id, double amps);
  // Servo `id`'s true position in counts (not rounded as the table's), if it is a servo on the bus.
  std::optional<double> true_position(std::uint8_t id) const;

 private:
  std::vector<SimulatedDevice> devices_;
  std::vector<ServoModel> models_;          // one per device, used for the servos
  std::vector<SensorModuleModel> modules_;  // one per device, used for the sensor modules
  std::vector<double> loads_;               // per device: external load current, A
  std::vector<std::chrono::nanoseconds>
      silent_;                  // per device: since the last instruction addressed to it
  void heard(std::uint8_t id);  // an instruction addressed `id` (the broadcast ID: all)
};

}  // namespace mavi::sim
