#pragma once
// The DCM driving the simulated bus over a real pty, in one process without DDS: mavi::SimBus and
// mavi::Dcm as the launch file would build them, each in its own thread, plus a context "driver"
// for the test or benchmark to publish commands and subscribe readings. Shared by the integration
// test and mavi_bench_dcm.
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "mavi/runtime/parameters.hpp"
#include "mavi/runtime/runtime.hpp"

namespace mavi::testing {

struct DcmOnSimBusOptions {
  std::string link;             // empty: /tmp/mavi_bus_<pid>
  std::string line = "socket";  // the simulator's `line`: socket or pty
  double corrupt_fraction = 0;
  std::uint64_t seed = 1;
  // SCHED_FIFO for the DCM's thread (80) and the simulated devices' (85), as on the robot, where
  // the DCM runs real-time and the devices on their own processors. 0: default scheduler.
  int dcm_realtime_priority = 0;
  int sim_realtime_priority = 0;
  std::map<std::string, ParameterValue> dcm_parameters;  // on top of params/dcm.yaml's defaults
  std::map<std::string, ParameterValue> sim_parameters;
};

class DcmOnSimBus {
 public:
  explicit DcmOnSimBus(const DcmOnSimBusOptions& options);
  ~DcmOnSimBus();

  ComponentContext& driver() { return *driver_; }
  void start() { runtime_.start(); }
  // Stops everything; dcm_report() keeps the DCM's figures as they were just before.
  void stop();
  // The DCM's own diagnostics (cycle figures, counters; updated every 10 cycles).
  Diagnostics::Report dcm_report() const;
  const std::string& link() const { return link_; }

 private:
  std::string link_;
  Runtime runtime_;
  ComponentContext* driver_ = nullptr;
  std::optional<Diagnostics::Report> final_report_;
};

}  // namespace mavi::testing
