// mavi_goal X Y [YAW] [--domain N] [--timeout S] — sends the robot (real or simulated) to a pose in
// `map` (m, m, rad; yaw 0 if left out) over DDS: publishes goal_pose, prints every change of
// navigation/status (planning, following, reached, failed: <why>, cancelled[: emergency stop]) and
// exits 0 when the goal was reached, 1 when it failed or was cancelled, 2 on a usage error. Ctrl-C
// cancels the goal (navigation/cancel) before it exits. Domain: --domain, else MAVI_DOMAIN_ID, else
// ROS_DOMAIN_ID, else 0.
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "mavi/cli/cli.hpp"
#include "mavi/runtime/runtime.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  int domain = 0;
  double timeout = 300, yaw = 0;
  std::optional<double> x, y;
  CLI::App app(
      "Sends the robot (real or simulated) to a pose in map over DDS and prints the navigation's "
      "status. Exits 0 when the goal was reached, 1 when it failed or was cancelled (Ctrl-C "
      "cancels it), 2 on a usage error.",
      "mavi_goal");
  mavi::cli::add_number(app, "x", x, Interval::any(), "m in map")->required();
  mavi::cli::add_number(app, "y", y, Interval::any(), "m in map")->required();
  mavi::cli::add_number(app, "yaw", yaw, Interval::any(), "rad in map");
  mavi::cli::add_domain_option(app, domain);
  mavi::cli::add_number(app, "--timeout", timeout, Interval::left_open(0, 86400),
                        "how long to wait for the result, s");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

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
  goal->pose().position().x(*x);
  goal->pose().position().y(*y);
  goal->pose().orientation().w(std::cos(yaw / 2));
  goal->pose().orientation().z(std::sin(yaw / 2));
  goal_pub->publish(std::move(goal));
  std::printf("mavi_goal: goal (%.2f, %.2f, %.2f) sent (domain %d)\n", *x, *y, yaw, domain);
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
      if (s.rfind("failed", 0) == 0 || s.rfind("cancelled", 0) == 0) return finish(1);
    }
  }
  std::cerr << "mavi_goal: no result within " << timeout << " s" << std::endl;
  return finish(1);
}
