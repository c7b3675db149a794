// mavi_station_probe [--domain N] [--seconds S] [--truth-rate HZ]
//
// The browser tests' truth: subscribes to what the robot really does over DDS and prints one JSON
// object per line on stdout, each with `topic`, `t` (the wall clock when it arrived, s since the
// epoch: the station's and the page's clock, for latencies) and the message's fields:
//   sim/ground_truth    x y yaw (map), vx vy wz (base_link)       at most --truth-rate per second
//   sim/arm_joints      q (the arm's six joints), tool {x y z qw qx qy qz} (base_link, by forward
//                       kinematics of params/arm.yaml), at most --truth-rate per second
//   ptru/state          pan tilt roll, requested and actual {w x y z}, view_error
//   arm/status          state goal goal_id progress result reason
//   gripper/state, base_gripper/state   state width force grasped object_width
//   cmd_vel/teleop      vx vy wz (each message)
//   estop               engaged
//   hmd/orientation     w x y z, stamp
// Prints {"topic":"ready"} once its readers exist. Runs until SIGINT/SIGTERM, --seconds, or (when
// stdin is a pipe or a socket) stdin closes.
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/cli/cli.hpp"
#include "mavi/manipulator/arm_description.hpp"
#include "mavi/manipulator/tool_frame.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/PtruState.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A JSON line under construction: numbers with enough digits for a clock in seconds; a number that
// is not finite becomes null (JSON has no NaN).
class Line {
 public:
  explicit Line(const std::string& topic) {
    out_.precision(17);
    out_ << "{\"topic\":\"" << topic << "\",\"t\":" << wall_now();
  }
  Line& num(const char* key, double v) {
    out_ << ",\"" << key << "\":";
    if (std::isfinite(v))
      out_ << v;
    else
      out_ << "null";
    return *this;
  }
  Line& text(const char* key, const std::string& v) {
    out_ << ",\"" << key << "\":\"";
    for (char c : v) {
      if (c == '"' || c == '\\')
        out_ << '\\' << c;
      else if (static_cast<unsigned char>(c) < 0x20)
        out_ << ' ';
      else
        out_ << c;
    }
    out_ << '"';
    return *this;
  }
  Line& boolean(const char* key, bool v) {
    out_ << ",\"" << key << "\":" << (v ? "true" : "false");
    return *this;
  }
  Line& quat(const char* key, double w, double x, double y, double z) {
    out_ << ",\"" << key << "\":{";
    out_.precision(12);
    out_ << "\"w\":" << w << ",\"x\":" << x << ",\"y\":" << y << ",\"z\":" << z << '}';
    out_.precision(17);
    return *this;
  }
  Line& raw(const char* key, const std::string& json) {
    out_ << ",\"" << key << "\":" << json;
    return *this;
  }
  // Writes the line (whole lines only: several callbacks print from several threads).
  void print() {
    out_ << "}\n";
    static std::mutex mutex;
    std::lock_guard<std::mutex> lock(mutex);
    const std::string s = out_.str();
    std::fwrite(s.data(), 1, s.size(), stdout);
    std::fflush(stdout);
  }

 private:
  std::ostringstream out_;
};

double stamp_seconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<double>(t.sec()) + 1e-9 * static_cast<double>(t.nanosec());
}

// At most `rate` lines per second of a topic (the truth comes at 100 Hz).
class Throttle {
 public:
  explicit Throttle(double rate) : period_(rate > 0 ? 1.0 / rate : 0.0) {}
  bool pass() {
    const double now = wall_now();
    if (now - last_ < period_ * 0.999) return false;
    last_ = now;
    return true;
  }

 private:
  double period_;
  double last_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  int domain = 0;
  double seconds = 0, truth_rate = 50;
  CLI::App app(
      "Prints what the (simulated) robot does, as JSON lines with their arrival time: the browser "
      "tests' truth.",
      "mavi_station_probe");
  mavi::cli::add_number(app, "--seconds", seconds, Interval::closed(0, 86400),
                        "stop after this long, s (0: until stdin closes or a signal)");
  mavi::cli::add_number(app, "--truth-rate", truth_rate, Interval::left_open(0, 1000),
                        "lines per second of sim/ground_truth and sim/arm_joints at most");
  mavi::cli::add_domain_option(app, domain);
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, on_signal);

  namespace mp = mavi::manipulator;
  const mp::ArmDescription arm = mp::load_arm_description(
      mavi::find_params_file("arm.yaml", "arm"),
      mavi::robot::RobotDescription::load(mavi::find_params_file("mavi.urdf", "urdf")));

  mavi::RuntimeOptions options;
  options.process_name = "mavi_station_probe";
  options.dds.domain_id = domain;
  options.diagnostics_period = mavi::Duration(0);
  mavi::Runtime runtime(options);
  auto& ctx = runtime.create_context("probe");
  Throttle truth_throttle(truth_rate), arm_throttle(truth_rate);
  using mavi::Qos;

  auto truth = ctx.create_subscription<nav_msgs::msg::Odometry>(
      "sim/ground_truth", Qos::reliable(10), [&](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        if (!truth_throttle.pass()) return;
        const auto& p = m->pose().pose();
        const auto& q = p.orientation();
        const double yaw = std::atan2(2 * (q.w() * q.z() + q.x() * q.y()),
                                      1 - 2 * (q.y() * q.y() + q.z() * q.z()));
        const auto& v = m->twist().twist();
        Line("sim/ground_truth")
            .num("stamp", stamp_seconds(m->header().stamp()))
            .num("x", p.position().x())
            .num("y", p.position().y())
            .num("yaw", yaw)
            .num("vx", v.linear().x())
            .num("vy", v.linear().y())
            .num("wz", v.angular().z())
            .print();
      });
  auto arm_joints = ctx.create_subscription<sensor_msgs::msg::JointState>(
      "sim/arm_joints", Qos::reliable(10),
      [&](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
        if (m->position().size() < 6 || !arm_throttle.pass()) return;
        mp::JointVector q{};
        std::ostringstream joints;
        joints.precision(9);
        joints << '[';
        for (std::size_t j = 0; j < 6; ++j) {
          q[j] = m->position()[j];
          joints << (j ? "," : "") << q[j];
        }
        joints << ']';
        mp::Vec3 tool;
        Eigen::Quaterniond orientation;
        mp::base_from_arm_pose(arm.mount, mp::forward_kinematics(arm.geometry, q), tool,
                               orientation);
        std::ostringstream t;
        t.precision(9);
        t << "{\"x\":" << tool[0] << ",\"y\":" << tool[1] << ",\"z\":" << tool[2]
          << ",\"qw\":" << orientation.w() << ",\"qx\":" << orientation.x()
          << ",\"qy\":" << orientation.y() << ",\"qz\":" << orientation.z() << '}';
        Line("sim/arm_joints").raw("q", joints.str()).raw("tool", t.str()).print();
      });
  auto ptru = ctx.create_subscription<mavi_msgs::msg::PtruState>(
      "ptru/state", Qos::sensor_data(), [&](std::shared_ptr<const mavi_msgs::msg::PtruState> m) {
        const auto& r = m->requested();
        const auto& a = m->actual();
        Line("ptru/state")
            .num("pan", m->pan())
            .num("tilt", m->tilt())
            .num("roll", m->roll())
            .quat("requested", r.w(), r.x(), r.y(), r.z())
            .quat("actual", a.w(), a.x(), a.y(), a.z())
            .num("view_error", m->view_error())
            .num("downlink_latency", m->downlink_latency())
            .print();
      });
  auto status = ctx.create_subscription<mavi_msgs::msg::ArmStatus>(
      "arm/status", Qos::latched(1), [&](std::shared_ptr<const mavi_msgs::msg::ArmStatus> m) {
        Line("arm/status")
            .text("state", m->state())
            .text("goal", m->goal())
            .num("goal_id", m->goal_id())
            .num("progress", m->progress())
            .text("result", m->result())
            .text("reason", m->reason())
            .print();
      });
  auto gripper_line = [](const std::string& topic) {
    return [topic](std::shared_ptr<const mavi_msgs::msg::GripperState> m) {
      Line(topic)
          .text("state", m->state())
          .num("width", m->width())
          .num("force", m->force())
          .boolean("grasped", m->grasped())
          .num("object_width", m->object_width())
          .print();
    };
  };
  auto gripper = ctx.create_subscription<mavi_msgs::msg::GripperState>(
      "gripper/state", Qos::latched(1), gripper_line("gripper/state"));
  auto base_gripper = ctx.create_subscription<mavi_msgs::msg::GripperState>(
      "base_gripper/state", Qos::latched(1), gripper_line("base_gripper/state"));
  auto teleop = ctx.create_subscription<geometry_msgs::msg::Twist>(
      "cmd_vel/teleop", Qos::reliable(10), [&](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
        Line("cmd_vel/teleop")
            .num("vx", m->linear().x())
            .num("vy", m->linear().y())
            .num("wz", m->angular().z())
            .print();
      });
  auto estop = ctx.create_subscription<std_msgs::msg::Bool>(
      "estop", Qos::latched(1), [&](std::shared_ptr<const std_msgs::msg::Bool> m) {
        Line("estop").boolean("engaged", m->data()).print();
      });
  auto hmd = ctx.create_subscription<geometry_msgs::msg::QuaternionStamped>(
      "hmd/orientation", Qos::sensor_data(),
      [&](std::shared_ptr<const geometry_msgs::msg::QuaternionStamped> m) {
        const auto& q = m->quaternion();
        Line("hmd/orientation")
            .num("w", q.w())
            .num("x", q.x())
            .num("y", q.y())
            .num("z", q.z())
            .num("stamp", stamp_seconds(m->header().stamp()))
            .print();
      });
  runtime.start();
  Line("ready").print();

  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  // When stdin is a pipe or a socket (node's child_process pipes are socket pairs), its closing
  // (the test ended, or died) ends the probe: no orphan left behind. Any other stdin (a terminal,
  // /dev/null) is not watched.
  struct stat in_stat {};
  const bool watch_stdin =
      fstat(0, &in_stat) == 0 && (S_ISFIFO(in_stat.st_mode) || S_ISSOCK(in_stat.st_mode));
  while (!g_stop && (seconds <= 0 || std::chrono::steady_clock::now() < until)) {
    pollfd in{.fd = 0, .events = POLLIN, .revents = 0};
    if (!watch_stdin) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } else if (poll(&in, 1, 100) > 0) {
      char buffer[256];
      if (read(0, buffer, sizeof buffer) <= 0) break;
    }
  }
  runtime.stop();
  return 0;
}
