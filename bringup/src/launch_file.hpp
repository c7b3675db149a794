#pragma once
// The launch file: which hosts, which processes on each, which components in each process, with
// which parameters and threads; plus the DDS domain, the discovery mode and QoS overrides.
//
//   domain: 0
//   clock: steady                    # steady | system
//   discovery: {mode: multicast}     # multicast | static_peers (peers: [ip, ...]) | server
//   (server: ip:port) qos: {chatter: {depth: 20}}      # per-topic overrides (see
//   mavi/runtime/qos.hpp) hosts:
//     robot:
//       processes:
//         robot_main:
//           standalone: false        # true: its own OS process even when everything runs in one
//           threads: {control: {realtime_priority: 80, cpu: 1, lock_memory: true}}
//           components:
//             - {type: mavi::Talker, name: talker, param_file: talker.yaml,
//                parameters: {rate_hz: 5}, thread: control}
//
// Everything is checked when the file is loaded, every component's parameters included, so that a
// mistake anywhere stops the launch before anything starts.
#include <string>
#include <vector>

#include "mavi/runtime/dds_transport.hpp"
#include "mavi/runtime/executor.hpp"
#include "mavi/runtime/parameters.hpp"
#include "mavi/runtime/qos.hpp"

namespace mavi::bringup {

class LaunchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ComponentSpec {
  std::string type;
  std::string name;
  std::string thread;  // empty: its own thread
  Parameters parameters;
};

struct ThreadSpec {
  std::string name;
  ThreadSettings settings;
};

struct ProcessSpec {
  std::string host;
  std::string name;
  bool standalone = false;
  std::vector<ThreadSpec> threads;
  std::vector<ComponentSpec> components;
};

struct LaunchSpec {
  std::string path;
  int domain = 0;
  std::string clock = "steady";
  DiscoveryConfig discovery;
  QosOverrides qos;
  std::vector<std::string> hosts;
  std::vector<ProcessSpec> processes;  // in file order
};

// Throws LaunchError (with file and line) or ParameterError.
LaunchSpec load_launch_file(const std::string& path);

}  // namespace mavi::bringup
