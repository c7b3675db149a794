// mavi_bench_dcm [--seconds S] [--corrupt FRACTION] [--no-realtime] [--line socket|pty] [--busy N]
//
// The DCM drives the simulated bus (the full MAVI layout, params/robot_bus.yaml) over a simulated
// serial line (a Unix socket, or a pty: --line) with 1 Mbps line timing, torque on, while a driver
// commands every joint at 100 Hz (wheels in velocity, arm, grippers and head in position), so that
// every cycle writes every goal. Prints the layout's computed budget and, last:
//   cycle_hz=<x> p50_cycle_us=<x> p99_cycle_us=<x> bus_utilization=<0..1> missed_cycles=<n>
//   crc_errors=<n>
// cycle times are wall times of the DCM's cycle callback (bus work and publishing); bus_utilization
// is the mean share of the line the cycles used (bytes × 10 bits / baud + return delays);
// missed_cycles counts periods in which no cycle ran, late_cycles (the line before) cycles that
// ended after the next one was due. --busy N runs N busy loops (normal priority) beside it, the
// load under which a pty's replies miss the DCM's window and the socket's do not.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "../dcm_on_sim_bus.hpp"
#include "mavi/cli/cli.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "sensor_msgs/msg/JointState.hpp"

namespace {

double value(const mavi::Diagnostics::Report& r, const std::string& key) {
  const auto it = r.values.find(key);
  return it == r.values.end() ? std::nan("") : std::stod(it->second);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60, corrupt = 0;
  bool no_realtime = false;
  std::string line = "socket";
  int busy = 0;
  CLI::App app(
      "The DCM drives the simulated bus (the full MAVI layout, params/robot_bus.yaml) over a "
      "simulated serial line with 1 Mbps line timing while a driver commands every joint at 100 "
      "Hz; prints, last, "
      "cycle_hz p50_cycle_us p99_cycle_us bus_utilization missed_cycles crc_errors.",
      "mavi_bench_dcm");
  mavi::cli::add_number(app, "--seconds", seconds, mavi::cli::Interval::left_open(0, 3600),
                        "how long to run, s");
  mavi::cli::add_number(app, "--corrupt", corrupt, mavi::cli::Interval::closed(0, 1),
                        "the fraction of reply bytes the bus corrupts");
  app.add_flag("--no-realtime", no_realtime,
               "the default scheduler (else SCHED_FIFO 80 for the DCM, 85 for the devices)");
  app.add_option("--line", line, "the simulated line: socket or pty")
      ->check(CLI::IsMember({"socket", "pty"}));
  mavi::cli::add_number(app, "--busy", busy, mavi::cli::Interval::closed(0, 64),
                        "busy loops (normal priority) to run beside it");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  const bool realtime = !no_realtime;
  std::atomic<bool> stop_busy{false};
  std::vector<std::thread> busy_loops;
  for (int i = 0; i < busy; ++i) {
    busy_loops.emplace_back([&stop_busy] {
      volatile std::uint64_t spin = 0;
      while (!stop_busy.load(std::memory_order_relaxed)) spin = spin + 1;
    });
  }
  using namespace mavi;
  testing::DcmOnSimBusOptions options;
  options.corrupt_fraction = corrupt;
  options.line = line;
  options.dcm_parameters["torque_on_start"] = true;
  // As deployed: the DCM's thread real-time, the devices (their own processors on the robot)
  // served above it. Without the privilege this degrades to a warning.
  options.dcm_realtime_priority = realtime ? 80 : 0;
  options.sim_realtime_priority = realtime ? 85 : 0;
  testing::DcmOnSimBus rig(options);
  auto commands = rig.driver().create_publisher<mavi_msgs::msg::JointCommand>("joint_commands",
                                                                              Qos::reliable(10));
  std::uint64_t joint_states = 0;
  auto states = rig.driver().create_subscription<sensor_msgs::msg::JointState>(
      "joint_states", Qos::sensor_data(),
      [&](std::shared_ptr<const sensor_msgs::msg::JointState>) { ++joint_states; });
  const Time t0 = rig.driver().now();
  rig.driver().create_timer(std::chrono::milliseconds(10), [&] {
    const double t = to_seconds(rig.driver().now() - t0);
    mavi_msgs::msg::JointCommand wheels;
    wheels.mode(mavi_msgs::msg::JointCommand_Constants::MODE_VELOCITY);
    wheels.name({"front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"});
    const double w = 3.0 * std::sin(t);
    wheels.velocity({w, -w, w, -w});
    commands->publish(std::move(wheels));
    mavi_msgs::msg::JointCommand arm;
    arm.mode(mavi_msgs::msg::JointCommand_Constants::MODE_POSITION);
    arm.name({"lift", "shoulder", "elbow", "wrist_yaw", "wrist_pitch", "wrist_roll", "gripper",
              "base_gripper", "ptru_pan", "ptru_tilt", "ptru_roll"});
    const double s = std::sin(0.5 * t);
    arm.position({0.3 + 0.01 * s, s, -s, 0.5 * s, 0.5 * s, s, 0.6 + 0.4 * s, 0.6 - 0.4 * s, s,
                  0.5 * s, 0.3 * s});
    commands->publish(std::move(arm));
  });
  rig.start();
  std::printf(
      "mavi_bench_dcm: %.0f s, corrupt %.4f, %s, full MAVI layout on %s (%s), %d busy loops\n",
      seconds, corrupt, realtime ? "SCHED_FIFO 80 (dcm) / 85 (devices)" : "default scheduler",
      rig.link().c_str(), line.c_str(), busy);
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  rig.stop();
  stop_busy = true;
  for (auto& t : busy_loops) t.join();
  const auto r = rig.dcm_report();
  std::printf(
      "joint_states=%llu rejected_command_entries=%.0f timeouts=%.0f late_cycles=%.0f "
      "cycle_max_us=%.0f "
      "bus_utilization_max=%.3f\n",
      static_cast<unsigned long long>(joint_states), value(r, "rejected_command_entries"),
      value(r, "timeouts"), value(r, "late_cycles"), value(r, "cycle_max_us"),
      value(r, "bus_utilization_max"));
  std::printf(
      "cycle_hz=%.2f p50_cycle_us=%.0f p99_cycle_us=%.0f bus_utilization=%.3f missed_cycles=%.0f "
      "crc_errors=%.0f\n",
      value(r, "cycle_hz"), value(r, "cycle_p50_us"), value(r, "cycle_p99_us"),
      value(r, "bus_utilization_mean"), value(r, "missed_cycles"), value(r, "crc_errors"));
  return 0;
}
