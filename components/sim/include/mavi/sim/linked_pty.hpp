#pragma once
// A pseudo-terminal that stands in for a device's serial port: raw on both sides, its slave side
// linked at a stable path (what the driver opens, as it would open /dev/ttyUSB0), and a slave
// descriptor kept open by us so that the driver may close and reopen the port (at another baud
// rate, say) without the pty going away. The baud rate the driver set on its side is readable, so
// the device can time its output as a real line would.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "mavi/sim/simulated_line.hpp"

namespace mavi::sim {

class LinkedPty : public SimulatedLine {
 public:
  // Opens the pty; if `link_path` is not empty, (re)creates a symlink there to the slave side.
  // Throws std::runtime_error naming what failed.
  LinkedPty(std::string link_path, std::uint32_t default_baud);
  ~LinkedPty() override;
  LinkedPty(const LinkedPty&) = delete;
  LinkedPty& operator=(const LinkedPty&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  const std::string& link_path() const override { return link_path_; }
  std::string device() const override { return "pty " + slave_path_; }
  std::uint32_t line_baud() const override;

  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override;
  bool write_all(std::span<const std::uint8_t> bytes) override;
  void flush_input() override;

 private:
  std::string link_path_;
  std::string slave_path_;
  std::uint32_t default_baud_;
  int master_ = -1;
  int own_slave_ = -1;
};

}  // namespace mavi::sim
