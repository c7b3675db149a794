#include "mavi/sim/simulated_line.hpp"

#include "mavi/sim/linked_pty.hpp"
#include "mavi/sim/socket_line_end.hpp"

namespace mavi::sim {

std::optional<LineKind> line_kind_from_name(std::string_view name) {
  if (name == "socket") return LineKind::kSocket;
  if (name == "pty") return LineKind::kPty;
  return std::nullopt;
}

std::unique_ptr<SimulatedLine> open_simulated_line(LineKind kind, std::string link_path,
                                                   std::uint32_t default_baud) {
  if (kind == LineKind::kPty)
    return std::make_unique<LinkedPty>(std::move(link_path), default_baud);
  return std::make_unique<SocketLineEnd>(std::move(link_path), default_baud);
}

}  // namespace mavi::sim
