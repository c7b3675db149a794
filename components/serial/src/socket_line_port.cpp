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
  while (pending_at_ >= pending_.size()) {
    const auto left =
        std::max(std::chrono::nanoseconds(0),
                 std::chrono::nanoseconds(deadline - std::chrono::steady_clock::now()));
    const timespec ts{static_cast<time_t>(left.count() / 1'000'000'000),
                      static_cast<long>(left.count() % 1'000'000'000)};
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::ppoll(&p, 1, &ts, nullptr);
    if (ready < 0) {
      if (errno == EINTR) return 0;
      fail(path_, "poll", errno);
    }
    if (ready == 0) return 0;
    pending_.resize(socket_line::kMaxRecord);
    const ssize_t n = ::recv(fd_, pending_.data(), pending_.size(), MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pending_.clear();
      continue;
    }
    if (n <= 0) {
      // The simulator went away: as on a pty whose master closed, nothing can arrive. Wait out
      // the timeout instead of returning at once, so a polling loop does not spin.
      pending_.clear();
      pending_at_ = 0;
      if (left.count() > 0) ::nanosleep(&ts, nullptr);
      return 0;
    }
    pending_.resize(static_cast<std::size_t>(n));
    pending_at_ = 1;
    if (pending_[0] != static_cast<std::uint8_t>(socket_line::Record::kBytes))
      pending_.clear();  // settings from the device: nothing a reader sees
  }
  const std::size_t n = std::min(buffer.size(), pending_.size() - pending_at_);
  std::memcpy(buffer.data(), pending_.data() + pending_at_, n);
  pending_at_ += n;
  return n;
}

void SerialPort::flush_socket_line() {
  pending_.clear();
  pending_at_ = 0;
  std::uint8_t sink[socket_line::kMaxRecord];
  while (::recv(fd_, sink, sizeof sink, MSG_DONTWAIT) > 0) {
  }
}

}  // namespace mavi::serial
