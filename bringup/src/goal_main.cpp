// mavi_goal X Y [YAW] [--domain N] [--timeout S] — sends the robot (real or simulated) to a pose in
// `map` (m, m, rad; yaw 0 if left out) over DDS: publishes goal_pose, prints every change of
// navigation/status (planning, following, reached, failed: <why>, cancelled) and exits 0 when the
// goal was reached, 1 when it failed or was cancelled, 2 on a usage error. Ctrl-C cancels the goal
// (navigation/cancel) before it exits. Domain: --domain, else MAVI_DOMAIN_ID, else 0.
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "mavi/runtime/runtime.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int usage(const std::string& why) {
  std::cerr << "mavi_goal: " << why
            << "\nusage: mavi_goal X Y [YAW] [--domain N] [--timeout S]   (map frame: m, m, rad)\n";
  return 2;
}

std::optional<double> number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = std::getenv("MAVI_DOMAIN_ID") ? std::atoi(std::getenv("MAVI_DOMAIN_ID")) : 0;
  double timeout = 300;
  std::vector<double> pose;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--domain" || arg == "--timeout") {
      if (i + 1 >= argc) return usage("missing value after " + arg);
      const auto v = number(argv[++i]);
      if (arg == "--domain") {
        if (!v || *v < 0 || *v > 232 || *v != std::floor(*v))
          return usage("--domain wants an integer in [0, 232]");
        domain = static_cast<int>(*v);
      } else {
        if (!v || *v <= 0 || *v > 86400) return usage("--timeout wants seconds in (0, 86400]");
        timeout = *v;
      }
      continue;
    }
    const auto v = number(arg);
    if (!v) return usage("'" + arg + "' is not a finite number or a known option");
    pose.push_back(*v);
  }
  if (pose.size() < 2 || pose.size() > 3) return usage("want X Y and optionally YAW");
  const double yaw = pose.size() == 3 ? pose[2] : 0.0;

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  mavi::RuntimeOptions options;
  options.process_name = "mavi_goal";
  options.dds.domain_id = domain;
  options.diagnostics_period = mavi::Duration(0);
  mavi::Runtime runtime(options);
  auto& ctx = runtime.create_context("goal");
  std::mutex mutex;
  std::vector<std::string> statuses;  // as they come
  auto status_sub = ctx.create_subscription<std_msgs::msg::String>(
      "navigation/status", mavi::Qos::latched(1),
      [&](std::shared_ptr<const std_msgs::msg::String> m) {
        std::lock_guard<std::mutex> lock(mutex);
        statuses.push_back(m->data());
      });
  auto goal_pub =
      ctx.create_publisher<geometry_msgs::msg::PoseStamped>("goal_pose", mavi::Qos::reliable(10));
  auto cancel_pub =
      ctx.create_publisher<std_msgs::msg::Bool>("navigation/cancel", mavi::Qos::reliable(10));
  runtime.start();
  auto finish = [&](int code) {
    runtime.stop();
    return code;
  };
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };

  // The navigator's latched status tells that it is there.
  std::size_t seen = 0;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!statuses.empty()) {
        seen = statuses.size();
        break;
      }
    }
    if (g_stop || elapsed() > 5) {
      std::cerr << "mavi_goal: no navigator on domain " << domain
                << " (nothing on navigation/status within 5 s)" << std::endl;
      return finish(1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let goal_pose match as well
  auto goal = std::make_unique<geometry_msgs::msg::PoseStamped>();
  goal->header().frame_id("map");
  goal->pose().position().x(pose[0]);
  goal->pose().position().y(pose[1]);
  goal->pose().orientation().w(std::cos(yaw / 2));
  goal->pose().orientation().z(std::sin(yaw / 2));
  goal_pub->publish(std::move(goal));
  std::printf("mavi_goal: goal (%.2f, %.2f, %.2f) sent (domain %d)\n", pose[0], pose[1], yaw,
              domain);
  std::fflush(stdout);
  while (elapsed() < timeout) {
    if (g_stop) {
      auto cancel = std::make_unique<std_msgs::msg::Bool>();
      cancel->data(true);
      cancel_pub->publish(std::move(cancel));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      std::printf("mavi_goal: cancelled\n");
      return finish(1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard<std::mutex> lock(mutex);
    for (; seen < statuses.size(); ++seen) {
      const std::string& s = statuses[seen];
      std::printf("mavi_goal: %s (%.1f s)\n", s.c_str(), elapsed());
      std::fflush(stdout);
      if (s == "reached") return finish(0);
      if (s.rfind("failed", 0) == 0 || s == "cancelled") return finish(1);
    }
  }
  std::cerr << "mavi_goal: no result within " << timeout << " s" << std::endl;
  return finish(1);
}
