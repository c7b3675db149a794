#include "mavi/sim/pty_bus_server.hpp"

#include "mavi/dcm/bus_master.hpp"

// termios2 (any baud) from <asm/termbits.h>; <pty.h> is avoided because it pulls in <termios.h>.
#include <asm/termbits.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace mavi::sim {
namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what + ": " + std::strerror(errno)); }

using dcm::line_time;  // 8N1: a start bit, 8 data bits and a stop bit per byte

}  // namespace

PtyBusServer::PtyBusServer(SimulatedBus& bus, std::string link_path, std::uint32_t default_baud)
    : bus_(bus), link_path_(std::move(link_path)), default_baud_(default_baud), decoder_(1 << 12) {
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
  tio.c_cflag = static_cast<tcflag_t>((tio.c_cflag & ~(CBAUD | CSIZE | PARENB | CSTOPB)) | CS8 | CREAD | CLOCAL | BOTHER);
  tio.c_ispeed = tio.c_ospeed = default_baud_;
  if (ioctl(own_slave_, TCSETS2, &tio) != 0) fail("TCSETS2");
  if (!link_path_.empty()) {
    std::error_code ec;
    std::filesystem::remove(link_path_, ec);
    std::filesystem::create_symlink(slave_path_, link_path_, ec);
    if (ec) {
      ::close(own_slave_);
      ::close(master_);
      throw std::runtime_error("cannot link " + link_path_ + " -> " + slave_path_ + ": " + ec.message());
    }
  }
}

PtyBusServer::~PtyBusServer() {
  if (!link_path_.empty()) {
    std::error_code ec;
    if (std::filesystem::read_symlink(link_path_, ec) == slave_path_) std::filesystem::remove(link_path_, ec);
  }
  ::close(own_slave_);
  ::close(master_);
}

std::uint32_t PtyBusServer::line_baud() const {
  termios2 tio{};
  if (ioctl(own_slave_, TCGETS2, &tio) == 0 && tio.c_ospeed > 0) return tio.c_ospeed;
  return default_baud_;
}

void PtyBusServer::set_faults(const Faults& faults) {
  std::lock_guard<std::mutex> lock(faults_mutex_);
  faults_ = faults;
  rng_.seed(faults.seed);
}

void PtyBusServer::run(const std::atomic<bool>& stop) {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // reply times to the µs, not the default 50 µs
  auto last = Clock::now();
  while (!stop.load()) {
    serve_once(std::chrono::milliseconds(1));
    const auto now = Clock::now();
    bus_.step(now - last);
    if (on_step_) on_step_(now - last);
    last = now;
  }
}

std::size_t PtyBusServer::serve_once(std::chrono::microseconds timeout) {
  pollfd p{master_, POLLIN, 0};
  const int ready = poll(&p, 1, static_cast<int>(timeout.count() / 1000));
  if (ready <= 0 || !(p.revents & POLLIN)) return 0;
  std::uint8_t buffer[4096];
  const ssize_t n = ::read(master_, buffer, sizeof buffer);
  if (n <= 0) return 0;
  const auto received = Clock::now();
  stats_.bytes_in += static_cast<std::uint64_t>(n);
  decoder_.feed(std::span(buffer, static_cast<std::size_t>(n)));
  std::size_t handled = 0;
  // Frames that failed their CRC (decoded before any later packet, so order is kept per read).
  while (auto id = decoder_.next_crc_failure()) {
    if (SimulatedDevice* device = bus_.device(*id)) {
      if (auto reply = device->crc_error_reply()) send_reply(*reply, received);
    }
  }
  while (auto packet = decoder_.next()) {
    if (packet->instruction == static_cast<std::uint8_t>(dcm::Instruction::kStatus)) continue;
    ++stats_.instructions;
    ++handled;
    answer(*packet, received);
  }
  return handled;
}

void PtyBusServer::answer(const dcm::Packet& instruction, Clock::time_point received) {
  write_on_line(dcm::encode(instruction).size(), bus_.handle(instruction), received);
}

void PtyBusServer::send_reply(const dcm::Packet& reply, Clock::time_point received) {
  write_on_line(0, {reply}, received);
}

void PtyBusServer::write_on_line(std::size_t instruction_bytes, const std::vector<dcm::Packet>& replies,
                                 Clock::time_point received) {
  const std::uint32_t baud = line_baud();
  std::unique_lock<std::mutex> faults_lock(faults_mutex_);
  const Faults faults = faults_;
  // The instruction had to cross the line before any device could start answering, and it could
  // only start once what was queued before it (Sync Writes written back to back) had left.
  Clock::time_point line_free = std::max(received, line_free_) + line_time(instruction_bytes, baud);
  line_free_ = line_free;
  for (const dcm::Packet& reply : replies) {
    const SimulatedDevice* device = bus_.device(reply.id);
    const auto delay = std::chrono::microseconds(2 * (device ? device->value("return_delay_time") : 250));
    std::vector<std::uint8_t> wire = dcm::encode(reply);
    if (faults.corrupt_fraction > 0) {
      std::bernoulli_distribution flip(faults.corrupt_fraction);
      std::uniform_int_distribution<int> mask(1, 255);
      for (auto& b : wire) {
        if (flip(rng_)) b ^= static_cast<std::uint8_t>(mask(rng_));
      }
    }
    line_free += delay + faults.extra_delay + line_time(wire.size(), baud);
    faults_lock.unlock();
    std::this_thread::sleep_until(line_free);
    std::size_t done = 0;
    while (done < wire.size()) {
      const ssize_t w = ::write(master_, wire.data() + done, wire.size() - done);
      if (w > 0) {
        done += static_cast<std::size_t>(w);
      } else if (w < 0 && errno != EINTR && errno != EAGAIN) {
        return;  // the master went away mid-reply; the next instruction starts afresh
      }
    }
    ++stats_.replies;
    stats_.bytes_out += wire.size();
    line_free_ = line_free;
    faults_lock.lock();
  }
}

}  // namespace mavi::sim
