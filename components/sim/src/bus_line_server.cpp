#include "mavi/sim/bus_line_server.hpp"

#include <sys/prctl.h>

#include <thread>

#include "mavi/dcm/bus_master.hpp"

namespace mavi::sim {
namespace {

using Clock = std::chrono::steady_clock;
using dcm::line_time;  // 8N1: a start bit, 8 data bits and a stop bit per byte

}  // namespace

BusLineServer::BusLineServer(SimulatedBus& bus, std::string link_path, std::uint32_t default_baud,
                             LineKind kind)
    : bus_(bus),
      line_(open_simulated_line(kind, std::move(link_path), default_baud)),
      decoder_(1 << 12) {}

BusLineServer::~BusLineServer() = default;

void BusLineServer::set_faults(const Faults& faults) {
  std::lock_guard<PriorityInheritingMutex> lock(faults_mutex_);
  faults_ = faults;
  rng_.seed(faults.seed);
}

void BusLineServer::run(const std::atomic<bool>& stop) {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // reply times to the µs, not the default 50 µs
  auto last = Clock::now();
  while (!stop.load()) {
    serve_once(std::chrono::milliseconds(1));
    const auto now = Clock::now();
    if (!external_stepping_) step(now - last);
    last = now;
  }
}

void BusLineServer::step(std::chrono::nanoseconds dt) {
  std::lock_guard<PriorityInheritingMutex> lock(bus_mutex_);
  bus_.step(dt);
  if (on_step_) on_step_(dt);
}

std::size_t BusLineServer::serve_once(std::chrono::microseconds timeout) {
  std::uint8_t buffer[4096];
  const std::size_t n = line_->read_some(buffer, timeout);
  if (n == 0) return 0;
  const auto received = Clock::now();
  stats_.bytes_in += n;
  decoder_.feed(std::span(buffer, n));
  std::size_t handled = 0;
  // Frames that failed their CRC (decoded before any later packet, so order is kept per read).
  while (auto id = decoder_.next_crc_failure()) {
    std::optional<dcm::Packet> reply;
    {
      std::lock_guard<PriorityInheritingMutex> lock(bus_mutex_);
      if (SimulatedDevice* device = bus_.device(*id)) reply = device->crc_error_reply();
    }
    if (reply) send_reply(*reply, received);
  }
  while (auto packet = decoder_.next()) {
    if (packet->instruction == static_cast<std::uint8_t>(dcm::Instruction::kStatus)) continue;
    ++stats_.instructions;
    ++handled;
    answer(*packet, received);
  }
  return handled;
}

void BusLineServer::answer(const dcm::Packet& instruction, Clock::time_point received) {
  std::vector<dcm::Packet> replies;
  {
    std::lock_guard<PriorityInheritingMutex> lock(bus_mutex_);
    replies = bus_.handle(instruction);
  }
  write_on_line(dcm::encode(instruction).size(), replies, received);
}

void BusLineServer::send_reply(const dcm::Packet& reply, Clock::time_point received) {
  write_on_line(0, {reply}, received);
}

void BusLineServer::write_on_line(std::size_t instruction_bytes,
                                  const std::vector<dcm::Packet>& replies,
                                  Clock::time_point received) {
  const std::uint32_t baud = line_->line_baud();
  std::unique_lock<PriorityInheritingMutex> faults_lock(faults_mutex_);
  const Faults faults = faults_;
  // The instruction had to cross the line before any device could start answering, and it could
  // only start once what was queued before it (Sync Writes written back to back) had left.
  Clock::time_point line_free = std::max(received, line_free_) + line_time(instruction_bytes, baud);
  line_free_ = line_free;
  for (const dcm::Packet& reply : replies) {
    std::int64_t delay_units = 250;
    {
      std::lock_guard<PriorityInheritingMutex> lock(bus_mutex_);
      if (const SimulatedDevice* device = bus_.device(reply.id))
        delay_units = device->value("return_delay_time");
    }
    const auto delay = std::chrono::microseconds(2 * delay_units);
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
    if (line_timing_) std::this_thread::sleep_until(line_free);
    if (!line_->write_all(wire))
      return;  // the master went away mid-reply; the next instruction starts afresh
    ++stats_.replies;
    stats_.bytes_out += wire.size();
    line_free_ = line_free;
    faults_lock.lock();
  }
}

}  // namespace mavi::sim
