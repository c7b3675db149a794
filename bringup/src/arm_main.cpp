// mavi_arm — moves the arm (real or simulated) from the command line, over DDS, and waits for the
// result:
//   mavi_arm pose X Y Z [PITCH YAW ROLL]    the tool to a pose in base_link (m, rad), straight line
//   mavi_arm joints NAME=VALUE ...           arm joints to values (m for the lift, rad)
//   mavi_arm gripper|base_gripper open|close|width W [--force N]
//   mavi_arm stop
// Options: --domain N (else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID, else 0), --timeout S (default
// 120), before or after the command.
// Prints the progress once a second and the result with its reason; exits 0 when the goal was
// reached (a gripper: reached or grasped), 1 when it was refused or aborted, 2 on a usage error.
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
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// NAME=VALUE, VALUE a number: one joint goal of `mavi_arm joints`.
std::optional<std::pair<std::string, double>> joint_goal(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == 0 || eq == std::string::npos) return std::nullopt;
  const auto v = mavi::cli::parse_number<double>(std::string_view(text).substr(eq + 1));
  if (!v) return std::nullopt;
  return std::make_pair(text.substr(0, eq), *v);
}

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  int domain = 0;
  double timeout = 120, force = 0;
  CLI::App app(
      "Moves the arm (real or simulated) over DDS and waits for the result. Exits 0 when the goal "
      "was reached (a gripper: reached or grasped), 1 when it was refused or aborted, 2 on a usage "
      "error.",
      "mavi_arm");
  // The options may come before or after the command, as they always could. The command is checked
  // after parsing (not by require_subcommand), so that an unknown word is named as such.
  app.fallthrough()->require_subcommand(0, 1);
  mavi::cli::add_domain_option(app, domain);
  mavi::cli::add_number(app, "--timeout", timeout, Interval::left_open(0, 3600),
                        "how long to wait for the result, s");
  mavi::cli::add_number(app, "--force", force, Interval::at_least(0),
                        "gripper, base_gripper: the most the fingers may squeeze with, N (0: the "
                        "gripper's default)");

  std::optional<double> x, y, z, pitch, yaw, roll;
  CLI::App* pose_command =
      app.add_subcommand("pose", "the tool to a pose in base_link (m, rad), in a straight line");
  mavi::cli::add_number(*pose_command, "x", x, Interval::any(), "m")->required();
  mavi::cli::add_number(*pose_command, "y", y, Interval::any(), "m")->required();
  mavi::cli::add_number(*pose_command, "z", z, Interval::any(), "m")->required();
  CLI::Option* pitch_option = mavi::cli::add_number(*pose_command, "pitch", pitch, Interval::any(),
                                                    "rad, positive lifts the tool (default 0)");
  mavi::cli::add_number(*pose_command, "yaw", yaw, Interval::any(), "rad (default 0)");
  CLI::Option* roll_option =
      mavi::cli::add_number(*pose_command, "roll", roll, Interval::any(), "rad (default 0)");
  pitch_option->needs(roll_option);  // X Y Z, or all six

  std::vector<std::string> assignments;
  app.add_subcommand("joints", "arm joints to values (m for the lift, rad)")
      ->add_option("goals", assignments, "NAME=VALUE ...")
      ->required()
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return joint_goal(text) ? "" : "'" + text + "' is not NAME=VALUE (VALUE a number)";
          },
          "NAME=VALUE"));

  std::string action;
  std::optional<double> width_goal;
  for (const std::string name : {"gripper", "base_gripper"}) {
    CLI::App* command =
        app.add_subcommand(name, "the " + std::string(name == "gripper" ? "arm's" : "base's") +
                                     " gripper: open, close, or width W (m between the fingers)");
    command->add_option("action", action, "open, close or width")
        ->required()
        ->check(CLI::IsMember({"open", "close", "width"}));
    mavi::cli::add_number(*command, "width", width_goal, Interval::at_least(0), "m, after width");
  }
  app.add_subcommand("stop", "hold where it is");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

  if (app.get_subcommands().empty())
    return mavi::cli::usage_error(app, "what to do? pose, joints, gripper, base_gripper or stop");
  const std::string what = app.get_subcommands().front()->get_name();
  const bool gripper = what == "gripper" || what == "base_gripper";
  if (gripper && (action == "width") != width_goal.has_value())
    return mavi::cli::usage_error(
        app, what + " " + action + ": width takes W (m), open and close take nothing");

  // Everything checked before anything is sent.
  geometry_msgs::msg::PoseStamped pose;
  sensor_msgs::msg::JointState joints;
  mavi_msgs::msg::GripperCommand grip;
  if (what == "pose") {
    const std::vector<double> v = {
        *x, *y, *z, pitch.value_or(0), yaw.value_or(0), roll.value_or(0)};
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
    for (const std::string& assignment : assignments) {
      const auto goal = *joint_goal(assignment);  // checked by the parser
      joints.name().push_back(goal.first);
      joints.position().push_back(goal.second);
    }
  } else if (gripper) {
    if (action == "open") {
      grip.action(mavi_msgs::msg::GripperCommand_Constants::OPEN);
    } else if (action == "close") {
      grip.action(mavi_msgs::msg::GripperCommand_Constants::CLOSE);
    } else {
      grip.action(mavi_msgs::msg::GripperCommand_Constants::MOVE);
      grip.width(*width_goal);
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
