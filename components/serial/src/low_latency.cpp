// SerialPort on a real adapter: asking the driver to hand bytes over as soon as they arrive.
//
// A USB-serial adapter batches what it receives: an FTDI chip sends its buffer to the host when
// it is full or when its latency timer runs out, 16 ms by default, which is longer than a whole
// 100 Hz bus cycle. ASYNC_LOW_LATENCY (TIOCSSERIAL) makes ftdi_sio set that timer to 1 ms; the
// timer itself is readable (and, with the right, writable) in sysfs. A pty or a driver without
// serial_struct support refuses TIOCGSERIAL: there is nothing to tune then.
#include <linux/serial.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "mavi/serial/serial_port.hpp"

namespace mavi::serial {
namespace {

// The FTDI latency timer of the tty behind `path` (a symlink such as /dev/serial/by-id/… is
// followed), if the driver has one.
std::filesystem::path latency_timer_file(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path device = std::filesystem::canonical(path, ec);
  if (ec) return {};
  const auto file =
      std::filesystem::path("/sys/class/tty") / device.filename() / "device" / "latency_timer";
  return std::filesystem::exists(file, ec) ? file : std::filesystem::path{};
}

}  // namespace

void SerialPort::request_low_latency() {
  serial_struct info{};
  if (ioctl(fd_, TIOCGSERIAL, &info) == 0 && !(info.flags & ASYNC_LOW_LATENCY)) {
    info.flags |= ASYNC_LOW_LATENCY;
    if (ioctl(fd_, TIOCSSERIAL, &info) != 0)
      notes_.push_back("cannot set ASYNC_LOW_LATENCY: " + std::string(std::strerror(errno)));
  }
  const std::filesystem::path timer = latency_timer_file(path_);
  if (timer.empty()) return;
  int ms = 0;
  if (!(std::ifstream(timer) >> ms) || ms <= 1) return;
  if (std::ofstream(timer) << 1 << std::flush) {
    int now = 0;
    if (std::ifstream(timer) >> now && now <= 1) return;
  }
  notes_.push_back("the adapter's latency timer (" + timer.string() + ") is " + std::to_string(ms) +
                   " ms and cannot be lowered (no write permission?): replies arrive up to that "
                   "late; set it to 1 with a udev rule");
}

}  // namespace mavi::serial
