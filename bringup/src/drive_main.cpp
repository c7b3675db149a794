// mavi_drive --vx V --vy V --wz W [--seconds S] [--topic cmd_vel] [--domain N]
//
// Drives the robot (real or simulated) from the command line: publishes geometry_msgs/Twist on
// `topic` at 20 Hz over DDS for S seconds, then a zero twist, and exits. The locomotion controller
// stops the base by itself when the commands stop (its watchdog), so an interrupted drive is safe.
// Domain: --domain, else MAVI_DOMAIN_ID, else 0 (as params/sim.yaml).
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>

#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/runtime/runtime.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int usage(const std::string& why) {
  std::cerr << "mavi_drive: " << why
            << "\nusage: mavi_drive [--vx m/s] [--vy m/s] [--wz rad/s] [--seconds S] [--topic "
               "cmd_vel] [--domain N]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double vx = 0, vy = 0, wz = 0, seconds = 2;
  std::string topic = "cmd_vel";
  int domain = std::getenv("MAVI_DOMAIN_ID") ? std::atoi(std::getenv("MAVI_DOMAIN_ID")) : 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage("missing value after " + arg);
    const std::string value = argv[++i];
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    const bool number = *end == '\0' && std::isfinite(v);
    if (arg == "--topic") {
      topic = value;
    } else if (!number) {
      return usage(arg + ": '" + value + "' is not a finite number");
    } else if (arg == "--vx") {
      vx = v;
    } else if (arg == "--vy") {
      vy = v;
    } else if (arg == "--wz") {
      wz = v;
    } else if (arg == "--seconds" && v > 0 && v <= 3600) {
      seconds = v;
    } else if (arg == "--domain" && v >= 0 && v <= 232 && v == std::floor(v)) {
      domain = static_cast<int>(v);
    } else {
      return usage("bad option or value: " + arg + " " + value);
    }
  }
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
