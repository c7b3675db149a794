#pragma once
// The base's command sources, one table in one file (params/command_sources.yaml), read by the two
// components that need it, as the bus layout is read by the DCM and the simulator:
//   - mavi::CollisionMonitor subscribes cmd_vel/<name> for each source (cmd_vel and
//     cmd_vel_stamped feed `default_source`) and re-checks a source's newest command for as long as
//     its timeout lasts;
//   - mavi::Locomotion's mux arbitrates them (command_mux.hpp): priority, timeout.
// So the list of sources has one owner and the two cannot disagree on it.
//
//   default_source: teleop            # cmd_vel and cmd_vel_stamped feed it
//   sources:                          # ties of priority go to the one listed first
//     - {name: safety, priority: 100, timeout_s: 0.2}
//     - ...
// Strict: an unknown key, a missing one, a wrong type, a value out of range (priority 0..1000,
// timeout 0.01..10 s), a name twice or one that is not a topic name segment ([A-Za-z0-9_],
// not starting with a digit) is an error naming the file, the line and the key.
#include <stdexcept>
#include <string>
#include <vector>

#include "mavi/locomotion/command_mux.hpp"

namespace mavi::locomotion {

class CommandSourcesError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CommandSources {
  std::vector<CommandSource> sources;  // in the file's order
  std::string default_source;          // one of them
  const CommandSource* find(const std::string& name) const;
};

CommandSources load_command_sources(const std::string& path);
// The same from text; `source` names it in errors.
CommandSources parse_command_sources(const std::string& yaml_text, const std::string& source);

}  // namespace mavi::locomotion
