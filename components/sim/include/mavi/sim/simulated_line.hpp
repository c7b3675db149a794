#pragma once
// The device end of a simulated serial line, at a stable path that a driver opens as it would
// /dev/ttyUSB0: either a Unix socket (socket_line_end.hpp, the default) or a pseudo-terminal
// (linked_pty.hpp, for programs that insist on a tty). Both survive the driver closing and
// reopening its port, and both tell the device the baud rate the driver set, so that the device
// can time its output as a real line would.
//
// Why the socket is the default: see mavi/serial/socket_line.hpp — a pty's bytes cross the kernel
// on a normal-priority kworker, which a busy machine delays by milliseconds.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mavi::sim {

class SimulatedLine {
 public:
  virtual ~SimulatedLine() = default;
  // The path the driver opens.
  virtual const std::string& link_path() const = 0;
  // What the path leads to, for a log line ("pty /dev/pts/3", "unix socket").
  virtual std::string device() const = 0;
  virtual std::uint32_t line_baud() const = 0;  // as the driver set it, else the default
  // What the driver wrote, waiting up to `timeout` for it (0 bytes on timeout).
  virtual std::size_t read_some(std::span<std::uint8_t> buffer,
                                std::chrono::microseconds timeout) = 0;
  // Writes every byte to the driver; false if it cannot (no driver on the line, or it went away).
  virtual bool write_all(std::span<const std::uint8_t> bytes) = 0;
  // Drops what the driver wrote and was not read yet.
  virtual void flush_input() = 0;
};

enum class LineKind { kSocket, kPty };

// "socket" or "pty"; nullopt for anything else.
std::optional<LineKind> line_kind_from_name(std::string_view name);

// Opens the line at `link_path` (replacing what is there). Throws std::runtime_error naming what
// failed.
std::unique_ptr<SimulatedLine> open_simulated_line(LineKind kind, std::string link_path,
                                                   std::uint32_t default_baud);

}  // namespace mavi::sim
