#pragma once
// Serves a SimulatedBus on a simulated serial line (simulated_line.hpp: a Unix socket by default,
// or a pseudo-terminal), so that a Protocol 2.0 master — the DCM, or any other program — talks to
// it through a serial port exactly as to real hardware.
//
// Line timing: a socket or a pty moves bytes at once, a 1 Mbps line does not. Each reply is written
// when it would have finished arriving on the real line: the instruction's own transmission, then
// for each reply in order the device's Return Delay Time (2 µs units) and the reply's bytes, 10
// bits each (8N1) at the baud rate the master set on its side of the line. The master therefore
// sees the cycle times real hardware would give, provided the serving thread runs when it should:
// give it a real-time priority (the simulator's `realtime_priority`) and the socket line, whose
// timing depends on nothing else.
//
// The line survives the master closing and reopening the port.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <random>
#include <string>

#include "mavi/dcm/decoder.hpp"
#include "mavi/sim/priority_inheriting_mutex.hpp"
#include "mavi/sim/simulated_bus.hpp"
#include "mavi/sim/simulated_line.hpp"

namespace mavi::sim {

class BusLineServer {
 public:
  struct Stats {
    std::uint64_t instructions = 0;
    std::uint64_t replies = 0;
    std::uint64_t bytes_in = 0;
    std::uint64_t bytes_out = 0;
  };

  // Opens the line at `link_path`, replacing what is there.
  BusLineServer(SimulatedBus& bus, std::string link_path, std::uint32_t default_baud = 1'000'000,
                LineKind kind = LineKind::kSocket);
  ~BusLineServer();
  BusLineServer(const BusLineServer&) = delete;
  BusLineServer& operator=(const BusLineServer&) = delete;

  const std::string& link_path() const { return line_->link_path(); }
  std::string device() const { return line_->device(); }

  // Faults to inject into what the devices send (seeded, so a run can be repeated).
  struct Faults {
    double corrupt_fraction = 0.0;             // each reply byte flipped with this probability
    std::chrono::microseconds extra_delay{0};  // added before every reply
    std::uint64_t seed = 1;
  };
  void set_faults(const Faults& faults);  // thread-safe: may be called while run() serves

  // Serves until `stop` becomes true, stepping the servos' motion about every millisecond, and
  // after each step calling `on_step` (the world that moves with the servos), on this thread.
  void run(const std::atomic<bool>& stop);
  void set_step_hook(std::function<void(std::chrono::nanoseconds)> on_step) {
    on_step_ = std::move(on_step);
  }
  // Under a simulated clock the world moves in the clock's steps, not the serving thread's: run()
  // then only serves, and the owner calls step(dt) (from any thread: the bus is locked).
  void set_step_externally(bool external) { external_stepping_ = external; }
  void step(std::chrono::nanoseconds dt);
  // Without line timing, replies go out at once (a simulated clock has no use for real-time
  // delays).
  void set_line_timing(bool on) { line_timing_ = on; }
  // Serves what arrives within `timeout`; returns the number of instructions handled.
  std::size_t serve_once(std::chrono::microseconds timeout);

  const Stats& stats() const { return stats_; }
  const dcm::PacketDecoder::Stats& decoder_stats() const { return decoder_.stats(); }

 private:
  void answer(const dcm::Packet& instruction, std::chrono::steady_clock::time_point received);
  void send_reply(const dcm::Packet& reply, std::chrono::steady_clock::time_point received);
  // Writes each reply when it would have finished arriving on the real line.
  void write_on_line(std::size_t instruction_bytes, const std::vector<dcm::Packet>& replies,
                     std::chrono::steady_clock::time_point received);

  SimulatedBus& bus_;
  PriorityInheritingMutex bus_mutex_;  // the serving thread and an external stepper share the bus
  std::function<void(std::chrono::nanoseconds)> on_step_;
  std::atomic<bool> external_stepping_{false};
  std::atomic<bool> line_timing_{true};
  std::unique_ptr<SimulatedLine> line_;
  dcm::PacketDecoder decoder_;
  Stats stats_;
  PriorityInheritingMutex faults_mutex_;
  Faults faults_;
  std::mt19937_64 rng_{1};
  std::chrono::steady_clock::time_point
      line_free_{};  // when the last byte on the line will have left it  // used by the serving
                     // thread only, seeded under faults_mutex_
};

}  // namespace mavi::sim
