#include "mavi/serial/serial_port.hpp"

// termios2 lives in <asm/termbits.h>, which clashes with <termios.h>: this file uses only it.
#include <asm/termbits.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "mavi/serial/socket_line.hpp"
#include "serial_failure.hpp"

namespace mavi::serial {

SerialPort::SerialPort(const std::string& path, std::uint32_t baud) : path_(path) {
  if (baud == 0) throw SerialError(path + ": baud rate 0");
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && S_ISSOCK(info.st_mode)) {
    baud_ = baud;
    connect_socket_line();
    return;
  }
  open_tty();
  try {
    set_baud(baud);
    request_low_latency();
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

void SerialPort::open_tty() {
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail(path_, "cannot open serial port", errno);
  try {
    if (!isatty(fd_)) throw SerialError(path_ + ": not a serial port (tty)");
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno == EWOULDBLOCK)
        throw SerialError(path_ + ": serial port is in use by another process");
      fail(path_, "flock", errno);
    }
    if (ioctl(fd_, TIOCEXCL) != 0) fail(path_, "TIOCEXCL", errno);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(other.fd_),
      baud_(other.baud_),
      socket_(other.socket_),
      received_(other.received_),
      notes_(std::move(other.notes_)) {
  other.fd_ = -1;
}

void SerialPort::set_baud(std::uint32_t baud) {
  if (baud == 0) throw SerialError(path_ + ": baud rate 0");
  if (socket_) {
    send_socket_record(socket_line::settings_record(baud));
    baud_ = baud;
    return;
  }
  termios2 tio{};
  if (ioctl(fd_, TCGETS2, &tio) != 0) fail(path_, "TCGETS2", errno);
  // Raw 8N1: no line discipline, no flow control, no translation, reads return what is there.
  tio.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                        IXON | IXOFF | IXANY);
  tio.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  tio.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD);
  tio.c_cflag |= CS8 | CREAD | CLOCAL | BOTHER;
  tio.c_ispeed = baud;
  tio.c_ospeed = baud;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (ioctl(fd_, TCSETS2, &tio) != 0)
    fail(path_, "cannot set " + std::to_string(baud) + " baud", errno);
  baud_ = baud;
}

void SerialPort::write_all(std::span<const std::uint8_t> bytes) {
  if (socket_) {
    socket_line::send_as_records(bytes, [this](std::span<const std::uint8_t> record) {
      send_socket_record(record);  // throws when it cannot
      return true;
    });
    return;
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      if (poll(&p, 1, 100) == 0) throw SerialError(path_ + ": write timed out (output blocked)");
    } else if (n < 0 && errno != EINTR) {
      fail(path_, "write", errno);
    }
  }
}

std::size_t SerialPort::read_some(std::span<std::uint8_t> buffer,
                                  std::chrono::microseconds timeout) {
  if (buffer.empty()) return 0;
  if (socket_) return read_socket_line(buffer, timeout);
  pollfd p{fd_, POLLIN, 0};
  const timespec ts{static_cast<time_t>(timeout.count() / 1'000'000),
                    static_cast<long>(timeout.count() % 1'000'000) * 1000};
  const int ready = ppoll(&p, 1, &ts, nullptr);
  if (ready < 0) {
    if (errno == EINTR) return 0;
    fail(path_, "poll", errno);
  }
  if (ready == 0) return 0;
  if (p.revents & (POLLERR | POLLNVAL))
    throw SerialError(path_ + ": serial port error (device gone?)");
  if ((p.revents & POLLHUP) && !(p.revents & POLLIN)) {
    // The other end is closed (a pty whose master went away): nothing can arrive. Wait out the
    // timeout instead of returning at once, so a polling loop does not spin.
    nanosleep(&ts, nullptr);
    return 0;
  }
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return 0;
    // A pty whose other side closed reads EIO until it reopens: report it as no data.
    if (errno == EIO) return 0;
    fail(path_, "read", errno);
  }
  return static_cast<std::size_t>(n);
}

void SerialPort::flush_input() {
  if (socket_) {
    flush_socket_line();
    return;
  }
  ioctl(fd_, TCFLSH, TCIFLUSH);
}

}  // namespace mavi::serial
