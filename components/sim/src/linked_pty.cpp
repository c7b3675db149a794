#include "mavi/sim/linked_pty.hpp"

// termios2 (any baud) from <asm/termbits.h>; <pty.h> is avoided because it pulls in <termios.h>.
#include <asm/termbits.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace mavi::sim {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

LinkedPty::LinkedPty(std::string link_path, std::uint32_t default_baud)
    : link_path_(std::move(link_path)), default_baud_(default_baud) {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) fail("posix_openpt");
  if (grantpt(master_) != 0 || unlockpt(master_) != 0) fail("grantpt/unlockpt");
  char name[128];
  if (ptsname_r(master_, name, sizeof name) != 0) fail("ptsname_r");
  slave_path_ = name;
  own_slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (own_slave_ < 0) fail("open " + slave_path_);
  // Raw on both sides: the line discipline must not echo or translate protocol bytes.
  termios2 tio{};
  if (ioctl(own_slave_, TCGETS2, &tio) != 0) fail("TCGETS2");
  tio.c_iflag = 0;
  tio.c_oflag = 0;
  tio.c_lflag = 0;
  tio.c_cflag = static_cast<tcflag_t>((tio.c_cflag & ~(CBAUD | CSIZE | PARENB | CSTOPB)) | CS8 |
                                      CREAD | CLOCAL | BOTHER);
  tio.c_ispeed = tio.c_ospeed = default_baud_;
  if (ioctl(own_slave_, TCSETS2, &tio) != 0) fail("TCSETS2");
  if (!link_path_.empty()) {
    std::error_code ec;
    std::filesystem::remove(link_path_, ec);
    std::filesystem::create_symlink(slave_path_, link_path_, ec);
    if (ec) {
      ::close(own_slave_);
      ::close(master_);
      throw std::runtime_error("cannot link " + link_path_ + " -> " + slave_path_ + ": " +
                               ec.message());
    }
  }
}

LinkedPty::~LinkedPty() {
  if (!link_path_.empty()) {
    std::error_code ec;
    if (std::filesystem::read_symlink(link_path_, ec) == slave_path_)
      std::filesystem::remove(link_path_, ec);
  }
  ::close(own_slave_);
  ::close(master_);
}

std::uint32_t LinkedPty::line_baud() const {
  termios2 tio{};
  if (ioctl(own_slave_, TCGETS2, &tio) == 0 && tio.c_ospeed > 0) return tio.c_ospeed;
  return default_baud_;
}

std::size_t LinkedPty::read_some(std::span<std::uint8_t> buffer,
                                 std::chrono::microseconds timeout) {
  pollfd p{master_, POLLIN, 0};
  const int ready = poll(&p, 1, static_cast<int>(timeout.count() / 1000));
  if (ready <= 0 || !(p.revents & POLLIN)) return 0;
  const ssize_t n = ::read(master_, buffer.data(), buffer.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

bool LinkedPty::write_all(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
    } else if (w < 0 && errno != EINTR && errno != EAGAIN) {
      return false;
    }
  }
  return true;
}

void LinkedPty::flush_input() {
  std::uint8_t sink[512];
  while (read_some(sink, std::chrono::microseconds(0)) > 0) {
  }
}

}  // namespace mavi::sim
