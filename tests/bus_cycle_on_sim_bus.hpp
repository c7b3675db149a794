#pragma once
// The fixture of the bus cycle's tests (dcm_bus_cycle_test.cpp: start-up, torque, commands;
// dcm_bus_faults_test.cpp: missing devices, resets, faults, a lossy link, corruption): the DCM's
// mavi::dcm::BusCycle against MAVI's simulated bus (params/robot_bus.yaml, the joints' limits from
// params/mavi.urdf) over a real pty, run at the real period.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mavi/dcm/bus_cycle.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/sim/bus_from_layout.hpp"
#include "mavi/sim/bus_line_server.hpp"

inline const std::string kLayoutFile = std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml";
inline const std::string kUrdfFile = std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf";

class BusCycleOnSimBus : public ::testing::Test {
 protected:
  void SetUp() override {
    layout = mavi::dcm::load_bus_layout(kLayoutFile);
    limits = mavi::dcm::joint_limits(layout, mavi::robot::RobotDescription::load(kUrdfFile));
    bus = mavi::sim::make_simulated_bus(kLayoutFile, {}, nullptr);
    link = "/tmp/mavi_bus_cycle_test_" + std::to_string(getpid());
    server = std::make_unique<mavi::sim::BusLineServer>(bus, link);
    resume();
    port = std::make_unique<mavi::serial::SerialPort>(link, layout.baud);
    master = std::make_unique<mavi::dcm::BusMaster>(*port);
    options.probe_period = std::chrono::milliseconds(100);
    // Generous: on a loaded test machine the simulated devices' thread may be late by
    // milliseconds, and these tests are about what the DCM does, not about scheduling.
    options.reply_timeout = std::chrono::milliseconds(20);
  }
  void TearDown() override { pause(); }
  // The simulated bus is the server thread's: change it only while that thread is paused.
  void pause() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  void resume() {
    stop = false;
    thread = std::thread([this] { server->run(stop); });
  }
  mavi::dcm::BusCycle& start_cycle() {
    cycle = std::make_unique<mavi::dcm::BusCycle>(*master, layout, limits, options);
    report = cycle->start(now);
    return *cycle;
  }
  // Runs `n` cycles at the real period (the servos move in real time).
  void run(int n) {
    auto next = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      now += options.period;
      last = cycle->run_cycle(now);
      for (const auto& e : last.events) events.push_back(e);
      next += options.period;
      std::this_thread::sleep_until(next);
    }
  }
  // Every wheel asked to turn at 1 rad/s.
  void drive_wheels() {
    const std::vector<std::string> names{"front_left_wheel", "front_right_wheel", "rear_left_wheel",
                                         "rear_right_wheel"};
    const std::vector<double> speed{1.0, 1.0, 1.0, 1.0};
    cycle->goals().apply({1, names, {}, speed, {}}, now);
  }
  const mavi::dcm::DeviceStatus& status(std::uint8_t id) { return *cycle->device(id); }
  double joint_position(std::uint8_t id) {
    const mavi::dcm::DeviceStatus& d = status(id);
    EXPECT_TRUE(d.fresh);
    return mavi::dcm::JointConversion(*d.spec, mavi::dcm::limits_of(limits, *d.spec))
        .position(static_cast<std::int32_t>(mavi::dcm::get_le(d.data, 6, 4)));
  }
  std::int64_t sim_value(std::uint8_t id, const char* item) {
    pause();
    const std::int64_t v = bus.device(id)->value(item);
    resume();
    return v;
  }
  bool any_event(const std::string& text) const {
    for (const auto& e : events) {
      if (e.find(text) != std::string::npos) return true;
    }
    return false;
  }

  mavi::dcm::BusLayout layout;
  mavi::dcm::JointLimitsByName limits;
  mavi::sim::SimulatedBus bus;
  std::string link;
  std::unique_ptr<mavi::sim::BusLineServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  std::unique_ptr<mavi::serial::SerialPort> port;
  std::unique_ptr<mavi::dcm::BusMaster> master;
  mavi::dcm::BusCycleOptions options;
  std::unique_ptr<mavi::dcm::BusCycle> cycle;
  mavi::dcm::CycleReport report, last;
  std::vector<std::string> events;
  std::chrono::nanoseconds now{0};
};
