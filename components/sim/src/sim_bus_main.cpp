// mavi_sim_bus --bus params/robot_bus.yaml --link <path> [--line socket|pty]
//
// Plays every device of the bus layout on a simulated serial line at <path> (a Unix socket, or a
// pseudo-terminal linked there), so that the DCM (or any Protocol 2.0 master) opens <path> as it
// would /dev/ttyUSB0. Runs until SIGINT/SIGTERM.
// Faults: --corrupt FRACTION (of reply bytes), --delay-us N (before every reply), --remove ID
// (repeatable), --hardware-error ID:BITS (e.g. 5:32 = overload), --seed S.
// Exit codes: 0 clean stop, 2 bad command line or layout.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "mavi/cli/cli.hpp"
#include "mavi/sim/bus_from_layout.hpp"
#include "mavi/sim/bus_line_server.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// ID:BITS of --hardware-error: a device ID in [0, 252] and its Hardware Error Status bits in
// [1, 255].
std::optional<std::pair<std::uint8_t, std::uint8_t>> hardware_error(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const auto id = mavi::cli::parse_number<int>(std::string_view(text).substr(0, colon));
  const auto bits = mavi::cli::parse_number<int>(std::string_view(text).substr(colon + 1));
  if (!id || !bits || *id < 0 || *id > 252 || *bits < 1 || *bits > 255) return std::nullopt;
  return std::make_pair(static_cast<std::uint8_t>(*id), static_cast<std::uint8_t>(*bits));
}

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  std::string bus_file, link, line = "socket";
  mavi::sim::BusLineServer::Faults faults;
  std::vector<int> removed;
  std::vector<std::string> hardware_errors;
  long delay_us = 0;
  CLI::App app(
      "Plays every device of a bus layout on a simulated serial line at a path (a Unix socket, or "
      "a pseudo-terminal linked there), so that the DCM (or any Protocol 2.0 master) opens it as "
      "it would /dev/ttyUSB0. Runs until SIGINT or SIGTERM. Exit codes: 0 clean stop, 2 bad "
      "command line or layout.",
      "mavi_sim_bus");
  app.add_option("--bus", bus_file, "the bus layout (params/robot_bus.yaml)")->required();
  app.add_option("--link", link, "the path to serve the line at")->required();
  app.add_option("--line", line,
                 "socket (timed by this program alone) or pty (for tools that need a tty)")
      ->check(CLI::IsMember({"socket", "pty"}));
  mavi::cli::add_number(app, "--corrupt", faults.corrupt_fraction, Interval::closed(0, 1),
                        "the fraction of reply bytes to corrupt");
  mavi::cli::add_number(app, "--delay-us", delay_us, Interval::closed(0, 1'000'000),
                        "extra delay before every reply, us");
  mavi::cli::add_numbers(app, "--remove", removed, Interval::closed(0, 252),
                         "start without this device (repeatable)");
  app.add_option("--hardware-error", hardware_errors,
                 "start this device with these Hardware Error Status bits, e.g. 5:32 = overload "
                 "(repeatable)")
      ->type_name("ID:BITS")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return hardware_error(text)
                       ? ""
                       : "'" + text + "' is not ID:BITS (ID in [0, 252], BITS in [1, 255])";
          },
          ""));
  mavi::cli::add_number(app, "--seed", faults.seed, Interval::any(),
                        "the seed of the corruption's random draws");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  faults.extra_delay = std::chrono::microseconds(delay_us);
  mavi::sim::BusFaultsAtStart at_start;
  for (int id : removed) at_start.removed.push_back(static_cast<std::uint8_t>(id));
  for (const std::string& text : hardware_errors)
    at_start.hardware_errors.push_back(*hardware_error(text));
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
    mavi::sim::BusLineServer server(bus, link, baud, *mavi::sim::line_kind_from_name(line));
    server.set_faults(faults);
    std::printf("mavi_sim_bus: serving the devices of %s on %s (%s)\n", bus_file.c_str(),
                link.c_str(), server.device().c_str());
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
