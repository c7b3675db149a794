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

namespace mavi::sim {

class LinkedPty {
 public:
  // Opens the pty; if `link_path` is not empty, (re)creates a symlink there to the slave side.
  // Throws std::runtime_error naming what failed.
  LinkedPty(std::string link_path, std::uint32_t default_baud);
  ~LinkedPty();
  LinkedPty(const LinkedPty&) = delete;
  LinkedPty& operator=(const LinkedPty&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  const std::string& link_path() const { return link_path_; }
  std::uint32_t line_baud() const;  // as the driver set it, else the default

  // What the driver wrote, waiting up to `timeout` for it (0 bytes on timeout).
  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout);
  // Writes every byte to the driver; false if it cannot (the pty is gone).
  bool write_all(std::span<const std::uint8_t> bytes);
  // Drops what the driver wrote and was not read yet.
  void flush_input();

 private:
  std::string link_path_;
  std::string slave_path_;
  std::uint32_t default_baud_;
  int master_ = -1;
  int own_slave_ = -1;
};

}  // namespace mavi::sim
