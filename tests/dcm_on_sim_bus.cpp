#include "dcm_on_sim_bus.hpp"

#include <unistd.h>

#include "mavi/runtime/registry.hpp"

namespace mavi::testing {
namespace {

RuntimeOptions in_process() {
  RuntimeOptions o;
  o.process_name = "dcm_on_sim_bus";
  o.enable_dds = false;
  o.diagnostics_period = Duration(0);
  return o;
}

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, type);
}

}  // namespace

DcmOnSimBus::DcmOnSimBus(const DcmOnSimBusOptions& options)
    : link_(options.link.empty() ? "/tmp/mavi_bus_" + std::to_string(getpid()) : options.link),
      runtime_(in_process()) {
  auto sim = options.sim_parameters;
  sim["link"] = link_;
  sim["line"] = options.line;
  sim["corrupt_fraction"] = options.corrupt_fraction;
  sim["seed"] = static_cast<std::int64_t>(options.seed);
  sim["realtime_priority"] = static_cast<std::int64_t>(options.sim_realtime_priority);
  if (!sim.count("world"))
    sim["world"] = std::string();  // the bus alone: nothing drives into walls
  runtime_.add_component("mavi::Simulator", "sim", resolve("mavi::Simulator", sim));
  auto dcm = options.dcm_parameters;
  dcm["port"] = link_;
  runtime_.executor("dcm", ThreadSettings{.realtime_priority = options.dcm_realtime_priority});
  runtime_.add_component("mavi::Dcm", "dcm", resolve("mavi::Dcm", dcm), "dcm");
  driver_ = &runtime_.create_context("driver");
}

DcmOnSimBus::~DcmOnSimBus() { runtime_.stop(); }

void DcmOnSimBus::stop() {
  if (!final_report_) final_report_ = dcm_report();
  runtime_.stop();
}

Diagnostics::Report DcmOnSimBus::dcm_report() const {
  if (final_report_) return *final_report_;
  for (const ComponentContext* c : runtime_.contexts()) {
    if (c->name() == "dcm") return c->diagnostics().report();
  }
  return {};
}

}  // namespace mavi::testing
