// mavi_arm — moves the arm (real or simulated) from the command line, over DDS, and waits for the
// result:
//   mavi_arm pose X Y Z [PITCH YAW ROLL]    the tool to a pose in base_link (m, rad), straight line
//   mavi_arm joints NAME=VALUE ...           arm joints to values (m for the lift, rad)
//   mavi_arm gripper|base_gripper open|close|width W [--force N]
//   mavi_arm stop
// Options: --domain N (else MAVI_DOMAIN_ID, else 0), --timeout S (default 120).
// Prints the progress once a second and the result with its reason; exits 0 when the goal was
// reached (a gripper: reached or grasped), 1 when it was refused or aborted, 2 on a usage error.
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
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int usage(const std::string& why) {
  std::cerr << "mavi_arm: " << why
            << "\nusage: mavi_arm pose X Y Z [PITCH YAW ROLL] | joints NAME=VALUE ... | "
               "gripper|base_gripper open|close|width W "
               "[--force N] | stop   [--domain N] [--timeout S]\n";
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
  double timeout = 120, force = 0;
  std::vector<std::string> words;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--domain" || arg == "--timeout" || arg == "--force") {
      if (i + 1 >= argc) return usage("missing value after " + arg);
      const auto v = number(argv[++i]);
      if (!v) return usage(arg + ": '" + argv[i] + "' is not a finite number");
      if (arg == "--domain" && (*v < 0 || *v > 232 || *v != std::floor(*v)))
        return usage("--domain: 0..232");
      if (arg == "--timeout" && (*v <= 0 || *v > 3600)) return usage("--timeout: (0, 3600] s");
      if (arg == "--force" && (*v < 0)) return usage("--force: >= 0 N");
      if (arg == "--domain") domain = static_cast<int>(*v);
      if (arg == "--timeout") timeout = *v;
      if (arg == "--force") force = *v;
    } else {
      words.push_back(arg);
    }
  }
  if (words.empty()) return usage("what to do?");
  const std::string what = words[0];
  const bool gripper = what == "gripper" || what == "base_gripper";
  if (what != "pose" && what != "joints" && what != "stop" && !gripper)
    return usage("unknown command '" + what + "'");

  // Everything checked before anything is sent.
  geometry_msgs::msg::PoseStamped pose;
  sensor_msgs::msg::JointState joints;
  mavi_msgs::msg::GripperCommand grip;
  if (what == "pose") {
    if (words.size() != 4 && words.size() != 7)
      return usage("pose needs X Y Z, or X Y Z PITCH YAW ROLL");
    std::vector<double> v;
    for (std::size_t i = 1; i < words.size(); ++i) {
      const auto x = number(words[i]);
      if (!x) return usage("pose: '" + words[i] + "' is not a finite number");
      v.push_back(*x);
    }
    v.resize(6, 0.0);
    pose.header().frame_id("base_link");
    pose.pose().position().x(v[0]);
    pose.pose().position().y(v[1]);
    pose.pose().position().z(v[2]);
    // R = Rz(yaw) Ry(−pitch) Rx(roll), as arm/pose_goal reads it (positive pitch lifts the tool).
    const double cy = std::cos(v[4] / 2), sy = std::sin(v[4] / 2), cp = std::cos(-v[3] / 2),
                 sp = std::sin(-v[3] / 2);
    const double cr = std::cos(v[5] / 2), sr = std::sin(v[5] / 2);
    pose.pose().orientation().w(cy * cp * cr + sy * sp * sr);
    pose.pose().orientation().x(cy * cp * sr - sy * sp * cr);
    pose.pose().orientation().y(cy * sp * cr + sy * cp * sr);
    pose.pose().orientation().z(sy * cp * cr - cy * sp * sr);
  } else if (what == "joints") {
    if (words.size() < 2) return usage("joints needs NAME=VALUE pairs");
    for (std::size_t i = 1; i < words.size(); ++i) {
      const auto eq = words[i].find('=');
      const auto v = eq == std::string::npos ? std::nullopt : number(words[i].substr(eq + 1));
      if (!v) return usage("joints: '" + words[i] + "' is not NAME=VALUE");
      joints.name().push_back(words[i].substr(0, eq));
      joints.position().push_back(*v);
    }
  } else if (gripper) {
    if (words.size() == 2 && words[1] == "open") {
      grip.action(mavi_msgs::msg::GripperCommand_Constants::OPEN);
    } else if (words.size() == 2 && words[1] == "close") {
      grip.action(mavi_msgs::msg::GripperCommand_Constants::CLOSE);
    } else if (words.size() == 3 && words[1] == "width" && number(words[2])) {
      grip.action(mavi_msgs::msg::GripperCommand_Constants::MOVE);
      grip.width(*number(words[2]));
    } else {
      return usage(what + " needs open, close or width W");
    }
    grip.max_force(force);
  }

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  mavi::RuntimeOptions options;
  options.process_name = "mavi_arm";
  options.dds.domain_id = domain;
  options.diagnostics_period = mavi::Duration(0);
  mavi::Runtime runtime(options);
  auto& ctx = runtime.create_context("arm_cli");
  std::mutex mutex;
  std::optional<mavi_msgs::msg::ArmStatus> status;
  std::optional<mavi_msgs::msg::GripperState> grip_state;
  std::uint64_t status_count = 0, grip_count = 0;
  auto status_sub = ctx.create_subscription<mavi_msgs::msg::ArmStatus>(
      "arm/status", mavi::Qos::latched(1), [&](std::shared_ptr<const mavi_msgs::msg::ArmStatus> m) {
        std::lock_guard<std::mutex> lock(mutex);
        status = *m;
        ++status_count;
      });
  std::shared_ptr<mavi::Subscription<mavi_msgs::msg::GripperState>> grip_sub;
  if (gripper) {
    grip_sub = ctx.create_subscription<mavi_msgs::msg::GripperState>(
        what + "/state", mavi::Qos::latched(1),
        [&](std::shared_ptr<const mavi_msgs::msg::GripperState> m) {
          std::lock_guard<std::mutex> lock(mutex);
          grip_state = *m;
          ++grip_count;
        });
  }
  auto pose_pub = ctx.create_publisher<geometry_msgs::msg::PoseStamped>("arm/pose_goal",
                                                                        mavi::Qos::reliable(10));
  auto joint_pub =
      ctx.create_publisher<sensor_msgs::msg::JointState>("arm/joint_goal", mavi::Qos::reliable(10));
  auto stop_pub = ctx.create_publisher<std_msgs::msg::Bool>("arm/stop", mavi::Qos::reliable(10));
  auto grip_pub = ctx.create_publisher<mavi_msgs::msg::GripperCommand>(what + "/command",
                                                                       mavi::Qos::reliable(10));
  runtime.start();
  auto finish = [&](int code) {
    runtime.stop();
    return code;
  };

  // The manipulator's latched status tells that it is there, and which goal it is on.
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  std::uint32_t goal_before = 0;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (status && (!gripper || grip_state)) {
        goal_before = status->goal_id();
        break;
      }
    }
    if (g_stop || elapsed() > 5) {
      std::cerr << "mavi_arm: no manipulator on domain " << domain
                << " (nothing on arm/status within 5 s)" << std::endl;
      return finish(1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the goal topics match as well
  std::uint64_t seen_status, seen_grip;
  {
    std::lock_guard<std::mutex> lock(mutex);
    seen_status = status_count;
    seen_grip = grip_count;
  }
  if (what == "pose") {
    pose_pub->publish(std::make_unique<geometry_msgs::msg::PoseStamped>(pose));
  } else if (what == "joints") {
    joint_pub->publish(std::make_unique<sensor_msgs::msg::JointState>(joints));
  } else if (what == "stop") {
    auto m = std::make_unique<std_msgs::msg::Bool>();
    m->data(true);
    stop_pub->publish(std::move(m));
  } else {
    grip_pub->publish(std::make_unique<mavi_msgs::msg::GripperCommand>(grip));
  }
  std::cout << "mavi_arm: " << what << " sent (domain " << domain << ")" << std::endl;
  double next_print = elapsed() + 1.0;
  bool saw_moving = false;
  while (!g_stop && elapsed() < timeout) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard<std::mutex> lock(mutex);
    if (gripper) {
      if (grip_count == seen_grip) continue;
      saw_moving |= grip_state->state() == "moving";
      if (!saw_moving || grip_state->state() == "moving") continue;
      std::printf("mavi_arm: %s %s, width %.1f mm%s\n", what.c_str(), grip_state->state().c_str(),
                  grip_state->width() * 1000,
                  grip_state->grasped()
                      ? (", holding an object of " +
                         std::to_string(grip_state->object_width() * 1000) + " mm")
                            .c_str()
                      : "");
      return finish(grip_state->state() == "reached" || grip_state->state() == "grasped" ? 0 : 1);
    }
    if (status_count == seen_status) continue;
    const auto& s = *status;
    if (what == "stop" || (s.goal_id() == goal_before && s.result() == "rejected")) {
      std::printf("mavi_arm: %s %s%s\n", what.c_str(),
                  what == "stop" ? s.state().c_str() : "rejected",
                  s.reason().empty() ? "" : (": " + s.reason()).c_str());
      return finish(what == "stop" ? 0 : 1);
    }
    if (s.goal_id() <= goal_before) continue;
    if (s.state() == "moving") {
      if (elapsed() >= next_print) {
        std::printf("mavi_arm: moving, %.0f %%\n", s.progress() * 100);
        next_print = elapsed() + 1.0;
      }
      continue;
    }
    std::printf("mavi_arm: goal %u %s%s\n", s.goal_id(), s.result().c_str(),
                s.reason().empty() ? "" : (": " + s.reason()).c_str());
    return finish(s.result() == "reached" ? 0 : 1);
  }
  std::cerr << "mavi_arm: no result within " << timeout << " s" << std::endl;
  return finish(1);
}
