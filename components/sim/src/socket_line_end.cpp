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
  pending_.clear();
  pending_at_ = 0;
}

bool SocketLineEnd::take_record() {
  pending_.resize(line::kMaxRecord);
  const ssize_t n = ::recv(port_, pending_.data(), pending_.size(), MSG_DONTWAIT);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
    pending_.clear();
    return true;
  }
  if (n <= 0) return false;
  pending_.resize(static_cast<std::size_t>(n));
  pending_at_ = 1;
  if (const auto baud = line::baud_of(pending_)) {
    // The port's settings: the first one is answered, so that the port knows it has the line.
    baud_ = *baud;
    pending_.clear();
    if (answered_) return true;
    answered_ = true;
    return send_record(port_, line::settings_record(*baud));
  }
  if (pending_[0] != static_cast<std::uint8_t>(line::Record::kBytes)) pending_.clear();
  return true;
}

std::size_t SocketLineEnd::read_some(std::span<std::uint8_t> buffer,
                                     std::chrono::microseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (pending_at_ >= pending_.size()) {
    const auto left =
        std::max(std::chrono::nanoseconds(0),
                 std::chrono::nanoseconds(deadline - std::chrono::steady_clock::now()));
    const timespec ts{static_cast<time_t>(left.count() / 1'000'000'000),
                      static_cast<long>(left.count() % 1'000'000'000)};
    pollfd p[2] = {{listener_, POLLIN, 0}, {port_, POLLIN, 0}};
    const int ready = ::ppoll(p, port_ >= 0 ? 2 : 1, &ts, nullptr);
    if (ready <= 0) return 0;
    if (p[0].revents & POLLIN) accept_port();
    if (port_ >= 0 && (p[1].revents & (POLLIN | POLLHUP | POLLERR)) && !take_record()) drop_port();
    if (left.count() == 0) break;
  }
  if (pending_at_ >= pending_.size()) return 0;
  const std::size_t n = std::min(buffer.size(), pending_.size() - pending_at_);
  std::memcpy(buffer.data(), pending_.data() + pending_at_, n);
  pending_at_ += n;
  return n;
}

bool SocketLineEnd::write_all(std::span<const std::uint8_t> bytes) {
  if (port_ < 0) return false;
  std::uint8_t record[line::kMaxRecord];
  record[0] = static_cast<std::uint8_t>(line::Record::kBytes);
  for (std::size_t at = 0; at < bytes.size(); at += line::kMaxPayload) {
    const std::size_t n = std::min(line::kMaxPayload, bytes.size() - at);
    std::memcpy(record + 1, bytes.data() + at, n);
    if (!send_record(port_, std::span(record, n + 1))) {
      drop_port();
      return false;
    }
  }
  return true;
}

void SocketLineEnd::flush_input() {
  pending_.clear();
  pending_at_ = 0;
  while (port_ >= 0) {
    pollfd p{port_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) break;
    if (!take_record()) {
      drop_port();
      break;
    }
    pending_.clear();  // line bytes are dropped; settings were applied by take_record
    pending_at_ = 0;
  }
}

}  // namespace mavi::sim
