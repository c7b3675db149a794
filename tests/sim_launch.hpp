#pragma once
// params/sim.yaml, `make run`'s launch, as tests run it in one process: its components with the
// launch's parameters, but where a test must differ: its own pty links under `dir` (no clash with
// `make run` or another test), no snapshot files or status lines, small, slower cameras and
// views (two cores shared with everything else), and the operator station on any free port.
#include <filesystem>
#include <map>
#include <string>

#include "launch_file.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"

namespace mavi::testing {

// The launch's parameters of a component, with `overrides` on top.
inline Parameters with(const bringup::ComponentSpec& c,
                       const std::map<std::string, ParameterValue>& overrides,
                       const std::string& test) {
  std::map<std::string, ParameterValue> values = c.parameters.values();
  for (const auto& [key, value] : overrides) values[key] = value;
  return Parameters(ComponentRegistry::instance().get(c.type).description.parameters, values,
                    test + " (" + c.name + ")");
}

// Per component type, what a test of the whole launch changes.
inline std::map<std::string, std::map<std::string, ParameterValue>> sim_test_overrides(
    const std::filesystem::path& dir) {
  const std::string bus = (dir / "bus").string(), lidar = (dir / "lidar").string();
  return {
      {"mavi::Simulator",
       {{"link", bus},
        {"lidar_link", lidar},
        {"snapshot_period_s", 0.0},
        {"camera_rate_hz", 10.0},
        {"camera_width", std::int64_t{160}},
        {"camera_height", std::int64_t{120}},
        {"status_period_s", 0.0}}},
      {"mavi::Dcm", {{"port", bus}}},
      {"mavi::Lidar", {{"port", lidar}}},
      {"mavi::HeadsetView",
       {{"view_width", std::int64_t{64}}, {"view_height", std::int64_t{64}}, {"rate_hz", 10.0}}},
      {"mavi::OperatorStation", {{"port", std::int64_t{0}}}},  // no clash with make run's 8080
  };
}

// Adds every component of every process of `launch` to `runtime` (one runtime for all, threads
// named <process>/<thread>), with sim_test_overrides(dir); returns the component types added.
inline std::vector<std::string> add_sim_launch(Runtime& runtime, const bringup::LaunchSpec& launch,
                                               const std::filesystem::path& dir,
                                               const std::string& test) {
  const auto overrides = sim_test_overrides(dir);
  std::vector<std::string> types;
  for (const bringup::ProcessSpec& process : launch.processes) {
    for (const bringup::ThreadSpec& t : process.threads)
      runtime.executor(process.name + "/" + t.name, t.settings);
    for (const bringup::ComponentSpec& c : process.components) {
      const auto o = overrides.find(c.type);
      runtime.add_component(c.type, c.name,
                            o == overrides.end() ? c.parameters : with(c, o->second, test),
                            c.thread.empty() ? "" : process.name + "/" + c.thread);
      types.push_back(c.type);
    }
  }
  return types;
}

}  // namespace mavi::testing
