#include "mavi/sim/socket_line_end.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "mavi/serial/socket_line.hpp"

namespace mavi::sim {
namespace {

namespace line = serial::socket_line;

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

bool send_record(int fd, std::span<const std::uint8_t> record) {
  for (;;) {
    const ssize_t n = ::send(fd, record.data(), record.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(record.size())) return true;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      // The driver does not read: as a real device's bytes would, they are lost after a while.
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, 100) > 0) continue;
    }
    return false;
  }
}

}  // namespace

SocketLineEnd::SocketLineEnd(std::string link_path, std::uint32_t default_baud)
    : link_path_(std::move(link_path)), default_baud_(default_baud), baud_(default_baud) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (link_path_.empty() || link_path_.size() >= sizeof address.sun_path)
    throw std::runtime_error("cannot serve a line on '" + link_path_ +
                             "': a socket path must have 1 to " +
                             std::to_string(sizeof address.sun_path - 1) + " characters");
  std::memcpy(address.sun_path, link_path_.c_str(), link_path_.size() + 1);
  std::error_code ec;
  std::filesystem::remove(link_path_, ec);  // an earlier run's socket or pty link
  listener_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listener_ < 0) fail("socket");
  if (::bind(listener_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(listener_, 4) != 0) {
    const int error = errno;
    ::close(listener_);
    errno = error;
    fail("cannot serve a line on " + link_path_);
  }
}

SocketLineEnd::~SocketLineEnd() {
  drop_port();
  ::close(listener_);
  std::error_code ec;
  std::filesystem::remove(link_path_, ec);
}

void SocketLineEnd::accept_port() {
  for (;;) {
    const int fd = ::accept4(listener_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) return;
    if (port_ >= 0 && port_closed()) drop_port();  // a port closed and opened again at once
    if (port_ >= 0) {
      ::close(fd);  // the line is in use: the newcomer's handshake sees it closed
      continue;
    }
    port_ = fd;
    baud_ = default_baud_;
    answered_ = false;
  }
}

bool SocketLineEnd::port_closed() const {
  pollfd p{port_, POLLRDHUP, 0};
  return ::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLRDHUP | POLLERR));
}

void SocketLineEnd::drop_port() {
  if (port_ >= 0) ::close(port_);
  port_ = -1;
  received_.clear();
}

bool SocketLineEnd::take_record() {
  const auto space = received_.space();
  const ssize_t n = ::recv(port_, space.data(), space.size(), MSG_DONTWAIT);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
  if (n <= 0) return false;
  if (const auto baud = line::baud_of(received_.accept(static_cast<std::size_t>(n)))) {
    // The port's settings: the first one is answered, so that the port knows it has the line.
    baud_ = *baud;
    if (answered_) return true;
    answered_ = true;
    return send_record(port_, line::settings_record(*baud));
  }
  return true;  // line bytes, now readable, or a record of no known kind: dropped
}

std::size_t SocketLineEnd::read_some(std::span<std::uint8_t> buffer,
                                     std::chrono::microseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (received_.drained()) {
    const timespec left = line::time_left(deadline);
    pollfd p[2] = {{listener_, POLLIN, 0}, {port_, POLLIN, 0}};
    const int ready = ::ppoll(p, port_ >= 0 ? 2 : 1, &left, nullptr);
    if (ready <= 0) return 0;
    if (p[0].revents & POLLIN) accept_port();
    if (port_ >= 0 && (p[1].revents & (POLLIN | POLLHUP | POLLERR)) && !take_record()) drop_port();
    if (left.tv_sec == 0 && left.tv_nsec == 0) break;
  }
  return received_.take(buffer);
}

bool SocketLineEnd::write_all(std::span<const std::uint8_t> bytes) {
  if (port_ < 0) return false;
  if (line::send_as_records(bytes, [this](auto record) { return send_record(port_, record); }))
    return true;
  drop_port();
  return false;
}

void SocketLineEnd::flush_input() {
  received_.clear();
  while (port_ >= 0) {
    pollfd p{port_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) break;
    if (!take_record()) {
      drop_port();
      break;
    }
    received_.clear();  // line bytes are dropped; settings were applied by take_record
  }
}

}  // namespace mavi::sim
