#include "mavi/locomotion/command_mux.hpp"

#include <cmath>
#include <stdexcept>

namespace mavi::locomotion {

CommandMux::CommandMux(std::vector<CommandSource> sources)
    : sources_(std::move(sources)), last_(sources_.size()) {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (!(sources_[i].timeout_s > 0))
      throw std::invalid_argument("command source '" + sources_[i].name + "': timeout must be > 0");
    for (std::size_t j = 0; j < i; ++j) {
      if (sources_[i].name == sources_[j].name)
        throw std::invalid_argument("command source '" + sources_[i].name + "' twice");
    }
  }
}

CommandMux::Result CommandMux::submit(const std::string& source, const Twist2D& c, double now_s) {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (sources_[i].name != source) continue;
    if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.wz)) {
      ++rejected_;
      return Result::kNotFinite;
    }
    last_[i] = std::pair{now_s, c};
    return Result::kAccepted;
  }
  ++rejected_;
  return Result::kUnknownSource;
}

std::optional<CommandMux::Active> CommandMux::active(double now_s) const {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (!last_[i] || now_s - last_[i]->first > sources_[i].timeout_s) continue;
    if (!best || sources_[i].priority > sources_[*best].priority) best = i;
  }
  if (!best) return std::nullopt;
  return Active{sources_[*best].name, last_[*best]->second};
}

}  // namespace mavi::locomotion
