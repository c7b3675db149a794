// mavi_drive --vx V --vy V --wz W [--seconds S] [--topic cmd_vel] [--domain N]
//
// Drives the robot (real or simulated) from the command line: publishes geometry_msgs/Twist on
// `topic` at 20 Hz over DDS for S seconds, then a zero twist, and exits. The locomotion controller
// stops the base by itself when the commands stop (its watchdog), so an interrupted drive is safe.
// Domain: --domain, else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID, else 0 (as params/sim.yaml).
#include <signal.h>

#include <atomic>
#include <iostream>
#include <string>
#include <thread>

#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/cli/cli.hpp"
#include "mavi/runtime/runtime.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  double vx = 0, vy = 0, wz = 0, seconds = 2;
  std::string topic = "cmd_vel";
  int domain = 0;
  CLI::App app(
      "Drives the robot (real or simulated): publishes geometry_msgs/Twist at 20 Hz for a while, "
      "then a zero twist.",
      "mavi_drive");
  mavi::cli::add_number(app, "--vx", vx, Interval::any(), "forward speed, m/s");
  mavi::cli::add_number(app, "--vy", vy, Interval::any(), "leftward speed, m/s");
  mavi::cli::add_number(app, "--wz", wz, Interval::any(), "turn rate, rad/s (counter-clockwise)");
  mavi::cli::add_number(app, "--seconds", seconds, Interval::left_open(0, 3600),
                        "how long to drive, s");
  app.add_option("--topic", topic, "the topic to publish on")->capture_default_str();
  mavi::cli::add_domain_option(app, domain);
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  mavi::RuntimeOptions options;
  options.process_name = "mavi_drive";
  options.dds.domain_id = domain;
  options.diagnostics_period = mavi::Duration(0);
  mavi::Runtime runtime(options);
  auto& ctx = runtime.create_context("drive");
  auto publisher = ctx.create_publisher<geometry_msgs::msg::Twist>(topic, mavi::Qos::reliable(10));
  runtime.start();
  std::cout << "mavi_drive: vx=" << vx << " vy=" << vy << " wz=" << wz << " for " << seconds
            << " s on " << topic << " (domain " << domain << ")" << std::endl;
  std::this_thread::sleep_for(
      std::chrono::milliseconds(500));  // let discovery match the controller
  auto twist = [&](double x, double y, double z) {
    geometry_msgs::msg::Twist t;
    t.linear().x(x);
    t.linear().y(y);
    t.angular().z(z);
    publisher->publish(std::move(t));
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!g_stop && std::chrono::steady_clock::now() < until) {
    twist(vx, vy, wz);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  twist(0, 0, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  runtime.stop();
  return 0;
}
