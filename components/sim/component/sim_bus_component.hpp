#pragma once
// mavi::SimBus — the simulated Dynamixel bus as a component: the devices of a bus layout behind a
// pseudo-terminal linked at `link`, served by a thread of their own (a device answers on its own
// time, not when an executor gets round to it), with the faults of pty_bus_server.hpp.
// The standalone form of the same thing is the mavi_sim_bus executable.
#include <atomic>
#include <memory>
#include <thread>

#include "mavi/runtime/component.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/sim/pty_bus_server.hpp"
#include "mavi/sim/simulated_bus.hpp"

namespace mavi::sim {


class SimBusComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit SimBusComponent(ComponentContext& context);
  ~SimBusComponent() override;

  void on_start() override;
  void on_stop() override;

 private:
  SimulatedBus bus_;
  std::unique_ptr<PtyBusServer> server_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace mavi::sim
