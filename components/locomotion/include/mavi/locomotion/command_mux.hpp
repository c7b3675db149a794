#pragma once
// Several named sources of velocity commands (teleop, navigation, safety, ...), each with a
// priority and a timeout, as twist_mux arbitrates them: the active command is that of the
// highest-priority source whose last command is younger than its timeout; ties go to the one
// declared first. A non-finite command is rejected (and counted), never stored.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavi/locomotion/mecanum_kinematics.hpp"

namespace mavi::locomotion {

struct CommandSource {
  std::string name;
  int priority = 0;
  double timeout_s = 0.2;
};

class CommandMux {
 public:
  explicit CommandMux(std::vector<CommandSource> sources);

  enum class Result { kAccepted, kUnknownSource, kNotFinite };
  Result submit(const std::string& source, const Twist2D& command, double now_s);

  struct Active {
    std::string source;
    Twist2D command;
  };
  std::optional<Active> active(double now_s) const;  // nothing: every source timed out
  std::uint64_t rejected() const { return rejected_; }
  const std::vector<CommandSource>& sources() const { return sources_; }

 private:
  std::vector<CommandSource> sources_;
  std::vector<std::optional<std::pair<double, Twist2D>>> last_;  // per source: time, command
  std::uint64_t rejected_ = 0;
};

}  // namespace mavi::locomotion
