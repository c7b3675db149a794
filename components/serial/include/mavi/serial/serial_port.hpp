#pragma once
// A serial port, as the DCM's Dynamixel bus and the RPLIDAR need one: raw 8N1, any baud rate
// (termios2 / BOTHER, so 1 Mbps and other non-standard rates work), reads with a deadline, and
// exclusive use: TIOCEXCL plus an advisory flock, so a second driver (or a stray terminal program)
// cannot talk over the first. Works the same on a USB-TTL adapter and on the slave side of a
// pseudo-terminal. Knows nothing of the protocols spoken over it.
//
// Latency: on a real adapter the port asks the driver for low latency (ASYNC_LOW_LATENCY, which
// sets an FTDI's latency timer to 1 ms instead of its 16 ms) and checks the FTDI latency timer in
// sysfs; what it could not get is in notes(), for the driver to log. A path that is a Unix socket
// is a simulated line (socket_line.hpp): the same calls, without termios, and without the kernel's
// normal-priority tty work between the two ends.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mavi/serial/socket_line.hpp"

namespace mavi::serial {

class SerialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SerialPort {
 public:
  // Throws SerialError naming the path and the reason (missing, busy, not a tty, bad baud).
  SerialPort(const std::string& path, std::uint32_t baud);
  ~SerialPort();
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&&) = delete;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void set_baud(std::uint32_t baud);
  std::uint32_t baud() const { return baud_; }

  // Writes every byte (or throws SerialError).
  void write_all(std::span<const std::uint8_t> bytes);
  // Waits up to `timeout` for input, then returns what is there (0 bytes on timeout).
  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout);
  // Drops unread input (a late reply from the previous cycle, say).
  void flush_input();

  const std::string& path() const { return path_; }
  // True on a simulated line (a Unix socket), false on a tty.
  bool simulated_line() const { return socket_; }
  // What the port could not tune for latency (empty when all is well), in words for a log.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  void open_tty();
  void request_low_latency();
  void connect_socket_line();
  void send_socket_record(std::span<const std::uint8_t> record);
  std::size_t read_socket_line(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout);
  void flush_socket_line();

  std::string path_;
  int fd_ = -1;
  std::uint32_t baud_ = 0;
  bool socket_ = false;
  socket_line::ReceivedRecord received_;  // on a simulated line: its bytes not yet read
  std::vector<std::string> notes_;
};

}  // namespace mavi::serial
