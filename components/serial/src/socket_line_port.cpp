// SerialPort on a simulated line (socket_line.hpp): records instead of termios.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "mavi/serial/serial_port.hpp"
#include "mavi/serial/socket_line.hpp"
#include "serial_failure.hpp"

namespace mavi::serial {
namespace {

constexpr int kHandshakeTimeoutMs = 2000;

}  // namespace

void SerialPort::connect_socket_line() {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path_.size() >= sizeof address.sun_path) throw SerialError(path_ + ": socket path too long");
  std::memcpy(address.sun_path, path_.c_str(), path_.size() + 1);
  fd_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd_ < 0) fail(path_, "socket", errno);
  socket_ = true;
  try {
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0)
      fail(path_, "cannot open simulated serial line", errno);
    send_socket_record(socket_line::settings_record(baud_));
    // The device answers with its settings; one that already serves a port closes this one.
    std::uint8_t record[socket_line::kMaxRecord];
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, kHandshakeTimeoutMs);
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) throw SerialError(path_ + ": the simulated line does not answer");
      const ssize_t n = ::recv(fd_, record, sizeof record, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw SerialError(path_ + ": serial port is in use by another process");
      if (socket_line::baud_of(std::span(record, static_cast<std::size_t>(n)))) break;
      // Line bytes before the answer belong to nobody yet: a real port would not have seen them.
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

void SerialPort::send_socket_record(std::span<const std::uint8_t> record) {
  for (;;) {
    const ssize_t n = ::send(fd_, record.data(), record.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(record.size())) return;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) == 0) throw SerialError(path_ + ": write timed out (output blocked)");
      continue;
    }
    fail(path_, "write", n < 0 ? errno : EIO);
  }
}

std::size_t SerialPort::read_socket_line(std::span<std::uint8_t> buffer,
                                         std::chrono::microseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (received_.drained()) {
    const timespec left = socket_line::time_left(deadline);
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::ppoll(&p, 1, &left, nullptr);
    if (ready < 0) {
      if (errno == EINTR) return 0;
      fail(path_, "poll", errno);
    }
    if (ready == 0) return 0;
    const auto space = received_.space();
    const ssize_t n = ::recv(fd_, space.data(), space.size(), MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) {
      // The simulator went away: as on a pty whose master closed, nothing can arrive. Wait out
      // the timeout instead of returning at once, so a polling loop does not spin.
      ::nanosleep(&left, nullptr);
      return 0;
    }
    received_.accept(static_cast<std::size_t>(n));  // the device's settings: nothing to read
  }
  return received_.take(buffer);
}

void SerialPort::flush_socket_line() {
  received_.clear();
  std::uint8_t sink[socket_line::kMaxRecord];
  while (::recv(fd_, sink, sizeof sink, MSG_DONTWAIT) > 0) {
  }
}

}  // namespace mavi::serial
