// mavi_sim_bus --bus params/robot_bus.yaml --link <path>
//
// Plays every device of the bus layout behind a pseudo-terminal linked at <path>, so that the DCM
// (or any Protocol 2.0 master) opens <path> as it would /dev/ttyUSB0. Runs until SIGINT/SIGTERM.
// Faults: --corrupt FRACTION (of reply bytes), --delay-us N (before every reply), --remove ID
// (repeatable), --hardware-error ID:BITS (e.g. 5:32 = overload), --seed S.
// Exit codes: 0 clean stop, 2 bad command line or layout.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "mavi/sim/bus_from_layout.hpp"
#include "mavi/sim/pty_bus_server.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

}  // namespace

constexpr const char* kUsage =
    "usage: mavi_sim_bus --bus <robot_bus.yaml> --link <path> [--corrupt F] [--delay-us N]\n"
    "                    [--remove ID]... [--hardware-error ID:BITS]... [--seed S]\n";

int usage(const std::string& why) {
  std::cerr << "mavi_sim_bus: " << why << "\n" << kUsage;
  return 2;
}

int main(int argc, char** argv) {
  std::string bus_file, link;
  mavi::sim::PtyBusServer::Faults faults;
  std::vector<int> removed;
  std::vector<std::pair<int, int>> hardware_errors;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (i + 1 >= argc) return usage("missing value after " + arg);
      const std::string value = argv[++i];
      std::size_t used = 0;
      if (arg == "--bus") {
        bus_file = value;
      } else if (arg == "--link") {
        link = value;
      } else if (arg == "--corrupt") {
        faults.corrupt_fraction = std::stod(value, &used);
        if (used != value.size() ||
            !(faults.corrupt_fraction >= 0 && faults.corrupt_fraction <= 1)) {
          return usage("--corrupt must be a fraction in [0, 1]");
        }
      } else if (arg == "--delay-us") {
        const long us = std::stol(value, &used);
        if (used != value.size() || us < 0 || us > 1'000'000)
          return usage("--delay-us must be in [0, 1000000]");
        faults.extra_delay = std::chrono::microseconds(us);
      } else if (arg == "--remove") {
        removed.push_back(std::stoi(value));
      } else if (arg == "--hardware-error") {
        const auto colon = value.find(':');
        if (colon == std::string::npos) return usage("--hardware-error needs ID:BITS");
        hardware_errors.emplace_back(std::stoi(value.substr(0, colon)),
                                     std::stoi(value.substr(colon + 1)));
      } else if (arg == "--seed") {
        faults.seed = std::stoull(value);
      } else {
        return usage("unknown option " + arg);
      }
    }
  } catch (const std::exception&) {
    return usage("a value is not a number");
  }
  if (bus_file.empty() || link.empty()) return usage("--bus and --link are required");
  mavi::sim::BusFaultsAtStart at_start;
  for (int id : removed) {
    if (id < 0 || id > 252) return usage("--remove " + std::to_string(id) + ": not a device ID");
    at_start.removed.push_back(static_cast<std::uint8_t>(id));
  }
  for (auto [id, bits] : hardware_errors) {
    if (id < 0 || id > 252 || bits < 1 || bits > 255)
      return usage("--hardware-error " + std::to_string(id) + ": bad ID or bits");
    at_start.hardware_errors.emplace_back(static_cast<std::uint8_t>(id),
                                          static_cast<std::uint8_t>(bits));
  }
  mavi::sim::SimulatedBus bus;
  std::uint32_t baud = 0;
  try {
    bus = mavi::sim::make_simulated_bus(bus_file, at_start, &baud);
  } catch (const std::exception& e) {
    std::cerr << "mavi_sim_bus: " << e.what() << "\n";
    return 2;
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  try {
    mavi::sim::PtyBusServer server(bus, link, baud);
    server.set_faults(faults);
    std::printf("mavi_sim_bus: serving the devices of %s on %s -> %s\n", bus_file.c_str(),
                link.c_str(), server.slave_path().c_str());
    std::fflush(stdout);
    server.run(g_stop);
    std::printf("mavi_sim_bus: %llu instructions, %llu replies, %llu CRC errors\n",
                static_cast<unsigned long long>(server.stats().instructions),
                static_cast<unsigned long long>(server.stats().replies),
                static_cast<unsigned long long>(server.decoder_stats().crc_errors));
  } catch (const std::exception& e) {
    std::cerr << "mavi_sim_bus: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
