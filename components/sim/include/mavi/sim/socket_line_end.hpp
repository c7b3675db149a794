#pragma once
// The device end of the simulated serial line on a Unix socket (the records of
// mavi/serial/socket_line.hpp): it listens at the link path and serves one port at a time; a
// second port that connects while one is served is closed at once, as a tty refuses a second
// open (TIOCEXCL). When the port goes away, the next one may connect.
#include <atomic>

#include "mavi/serial/socket_line.hpp"

#include "mavi/sim/simulated_line.hpp"

namespace mavi::sim {

class SocketLineEnd : public SimulatedLine {
 public:
  SocketLineEnd(std::string link_path, std::uint32_t default_baud);
  ~SocketLineEnd() override;
  SocketLineEnd(const SocketLineEnd&) = delete;
  SocketLineEnd& operator=(const SocketLineEnd&) = delete;

  const std::string& link_path() const override { return link_path_; }
  std::string device() const override { return "unix socket"; }
  std::uint32_t line_baud() const override { return baud_.load(); }
  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override;
  bool write_all(std::span<const std::uint8_t> bytes) override;
  void flush_input() override;

 private:
  void accept_port();
  bool port_closed() const;
  void drop_port();
  // Takes one record from the port; false when the port went away.
  bool take_record();

  std::string link_path_;
  std::uint32_t default_baud_;
  std::atomic<std::uint32_t> baud_;
  int listener_ = -1;
  int port_ = -1;                                 // the driver's connection, -1 when none
  bool answered_ = false;                         // its first settings record was answered
  serial::socket_line::ReceivedRecord received_;  // its line bytes not yet read
};

}  // namespace mavi::sim
