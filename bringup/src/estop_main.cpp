// mavi_estop on|off [--domain N] [--wait S] — engages or releases the emergency stop of the robot
// (real or simulated) over DDS: publishes true or false on the latched `estop` topic
// (mavi/runtime/emergency_stop.hpp), once at least one component has matched or `--wait` has run
// out. The operator's station is the stop's main user; this is for a shell beside the robot.
//
// The components keep the last value they received after this tool exits: `on` holds until an
// `off`. Exits 0 when some component was there to hear it, 1 when none matched within --wait (the
// message was still published, for any that match while it runs), 2 on a usage error. Domain:
// --domain, else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID, else 0 (as params/sim.yaml).
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include "mavi/cli/cli.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/runtime.hpp"

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  std::string state;
  double wait = 3;
  int domain = 0;
  CLI::App app(
      "Engages (on) or releases (off) the robot's emergency stop: publishes the latched estop "
      "topic. Exits 0 when a component matched, 1 when none did within --wait, 2 on a usage error.",
      "mavi_estop");
  app.add_option("state", state, "on (engage) or off (release)")
      ->required()
      ->check(CLI::IsMember({"on", "off"}));
  mavi::cli::add_number(app, "--wait", wait, Interval::left_open(0, 60),
                        "how long to wait for the components to match, s");
  mavi::cli::add_domain_option(app, domain);
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

  mavi::RuntimeOptions options;
  options.process_name = "mavi_estop";
  options.dds.domain_id = domain;
  options.diagnostics_period = mavi::Duration(0);
  mavi::Runtime runtime(options);
  auto& ctx = runtime.create_context("estop");
  auto publisher = ctx.create_publisher(mavi::commands_emergency_stop("mavi_estop"));
  runtime.start();
  // Discovery takes a moment; the components that obey the stop are four, but one is enough to
  // know the robot is there. A little longer after the first, so that the others match too.
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
  while (publisher->subscriber_count() == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (publisher->subscriber_count() > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std_msgs::msg::Bool m;
  m.data(state == "on");
  publisher->publish(std::move(m));
  const std::size_t heard = publisher->subscriber_count();
  // Reliable: give the samples time to be acknowledged before the writer goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  runtime.stop();
  if (heard == 0) {
    std::cerr << "mavi_estop: no component subscribes estop on domain " << domain << " (waited "
              << wait << " s); published anyway" << std::endl;
    return 1;
  }
  std::cout << "mavi_estop: " << (state == "on" ? "engaged" : "released") << " (" << heard
            << " subscriber" << (heard == 1 ? "" : "s") << ", domain " << domain << ")"
            << std::endl;
  return 0;
}
