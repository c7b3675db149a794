#pragma once
// What a component's test needs around it: an in-process runtime (no DDS, no diagnostics topic),
// usually on a simulated clock; the component built with its declared defaults and a few values
// on top; the clock run forward; and the check that the component created exactly the topics its
// description declares (port.hpp). One place for what every component test did by hand.
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "mavi/runtime/clock.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"

namespace mavi::testing {

// In one process, nothing on the network; `clock` null: the steady clock.
inline std::unique_ptr<Runtime> in_process_runtime(std::shared_ptr<Clock> clock = nullptr) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  options.clock = std::move(clock);
  return std::make_unique<Runtime>(options);
}

// Builds `type` as `name` with its declared defaults and `values` on top (checked as a launch
// file's would be).
inline Component& add_component(Runtime& runtime, const std::string& type, const std::string& name,
                                const std::map<std::string, ParameterValue>& values = {},
                                const std::string& executor = "") {
  const auto& schema = ComponentRegistry::instance().get(type).description.parameters;
  return runtime.add_component(type, name, Parameters(schema, values, "test (" + name + ")"),
                               executor);
}

// Advances `clock` by `d` in steps of `step`, running everything due after each.
inline void run_for(Runtime& runtime, SimClock& clock, Duration d,
                    Duration step = std::chrono::milliseconds(1)) {
  const Time until = clock.now() + d;
  while (clock.now() < until) {
    clock.advance(step);
    runtime.spin_some();
  }
}

// The context of the component or bare context `name`.
inline const ComponentContext& context_of(const Runtime& runtime, const std::string& name) {
  for (const ComponentContext* c : runtime.contexts())
    if (c->name() == name) return *c;
  throw std::invalid_argument("no component named '" + name + "'");
}

// Where component `name` created other topics than its description declares, one line each
// (empty: they agree; every declared topic without a condition must have been created).
inline std::string endpoint_mismatches_of(const Runtime& runtime, const std::string& name) {
  const ComponentContext& c = context_of(runtime, name);
  std::string out;
  for (const std::string& line : endpoint_mismatches(
           ComponentRegistry::instance().get(c.type()).description, c.endpoints(), true))
    out += line + "\n";
  return out;
}

}  // namespace mavi::testing
