// mavi_head — plays the user's HMD from the command line, over DDS: publishes
// geometry_msgs/QuaternionStamped on hmd/orientation at 60 Hz, stamped now, frame base_link.
//   mavi_head --pan-deg P [--tilt-deg T] [--roll-deg R] [--seconds S]   turn to there and hold
//   mavi_head --trace FILE [--seconds S]                                 replay a head trace
//                                                                       (head_trace.hpp's formats)
// Options: --snapshot PATH (at the end, the headset view's left eye as a PNG, via
// headset/snapshot), --domain N (else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID, else 0). Tilt positive
// looks down, as the PTRU's tilt joint. Prints what mavi::Ptru reports on ptru/state once a second.
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/cli/cli.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/head_trace.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/PtruState.hpp"
#include "std_msgs/msg/String.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  using namespace mavi::ptru;
  using mavi::cli::Interval;
  double pan_deg = 0, tilt_deg = 0, roll_deg = 0, seconds = 3;
  std::string trace_file, snapshot;
  int domain = 0;
  CLI::App app(
      "Plays the user's HMD over DDS: geometry_msgs/QuaternionStamped on hmd/orientation at 60 Hz "
      "(stamped now, frame base_link), to angles held or a head trace replayed; prints what "
      "mavi::Ptru reports on ptru/state once a second.",
      "mavi_head");
  CLI::Option* pan = mavi::cli::add_number(app, "--pan-deg", pan_deg, Interval::any(),
                                           "turn the head to this pan, deg");
  CLI::Option* tilt = mavi::cli::add_number(app, "--tilt-deg", tilt_deg, Interval::any(),
                                            "and this tilt, deg (positive looks down, as the "
                                            "PTRU's tilt joint)");
  CLI::Option* roll =
      mavi::cli::add_number(app, "--roll-deg", roll_deg, Interval::any(), "and this roll, deg");
  app.add_option("--trace", trace_file, "replay this head trace (head_trace.hpp's formats)")
      ->excludes(pan)
      ->excludes(tilt)
      ->excludes(roll);
  mavi::cli::add_number(app, "--seconds", seconds, Interval::left_open(0, 3600),
                        "how long to play, s");
  app.add_option("--snapshot", snapshot,
                 "at the end, save the headset view's left eye as a PNG here (headset/snapshot)");
  mavi::cli::add_domain_option(app, domain);
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  const bool pose = pan->count() + tilt->count() + roll->count() > 0;
  if (!pose && trace_file.empty())
    return mavi::cli::usage_error(app,
                                  "give angles (--pan-deg, --tilt-deg, --roll-deg) or --trace");
  const double pan_rad = pan_deg * M_PI / 180, tilt_rad = tilt_deg * M_PI / 180,
               roll_rad = roll_deg * M_PI / 180;
  HeadTrace trace;
  if (!trace_file.empty()) {
    try {
      trace = load_head_trace(trace_file);
    } catch (const std::exception& e) {
      std::cerr << "mavi_head: " << e.what() << "\n";
      return 1;
    }
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  mavi::RuntimeOptions options;
  options.process_name = "mavi_head";
  options.dds.domain_id = domain;
  options.diagnostics_period = mavi::Duration(0);
  // The HMD's stamps are compared with the robot's clock: wall time, synchronized between hosts
  // (the launch files run on the system clock too).
  options.clock = std::make_shared<mavi::SystemClock>();
  mavi::Runtime runtime(options);
  auto& ctx = runtime.create_context("head_cli");
  auto hmd = ctx.create_publisher<geometry_msgs::msg::QuaternionStamped>("hmd/orientation",
                                                                         mavi::Qos::sensor_data());
  auto snap =
      ctx.create_publisher<std_msgs::msg::String>("headset/snapshot", mavi::Qos::reliable(5));
  std::mutex mutex;
  std::optional<mavi_msgs::msg::PtruState> state;
  auto state_sub = ctx.create_subscription<mavi_msgs::msg::PtruState>(
      "ptru/state", mavi::Qos::sensor_data(),
      [&](std::shared_ptr<const mavi_msgs::msg::PtruState> m) {
        std::lock_guard<std::mutex> lock(mutex);
        state = *m;
      });
  runtime.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery
  const Eigen::Quaterniond target = orientation_of({pan_rad, tilt_rad, roll_rad});
  const auto started = std::chrono::steady_clock::now();
  double next_print = 1.0;
  for (;;) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (g_stop || t > seconds) break;
    const Eigen::Quaterniond q =
        trace.empty() ? target
                      : orientation_at(trace, trace.front().t +
                                                  std::fmod(t, trace.back().t - trace.front().t));
    auto m = std::make_unique<geometry_msgs::msg::QuaternionStamped>();
    mavi::stamp(m->header(), ctx.now(), "base_link");
    m->quaternion().w(q.w());
    m->quaternion().x(q.x());
    m->quaternion().y(q.y());
    m->quaternion().z(q.z());
    hmd->publish(std::move(m));
    if (t >= next_print) {
      next_print += 1.0;
      std::lock_guard<std::mutex> lock(mutex);
      if (state) {
        std::printf(
            "mavi_head: head pan %.1f tilt %.1f roll %.1f deg, %.1f deg from the HMD, latency %.0f "
            "ms (servo %.0f, downlink %.0f)\n",
            state->pan() * 180 / M_PI, state->tilt() * 180 / M_PI, state->roll() * 180 / M_PI,
            state->view_error() * 180 / M_PI, state->latency() * 1000,
            state->servo_latency() * 1000, state->downlink_latency() * 1000);
      } else {
        std::printf("mavi_head: no ptru/state yet (is mavi::Ptru running on domain %d?)\n", domain);
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(16667));
  }
  if (!snapshot.empty()) {
    auto m = std::make_unique<std_msgs::msg::String>();
    m->data(snapshot);
    snap->publish(std::move(m));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::printf("mavi_head: asked the headset view for %s\n", snapshot.c_str());
  }
  runtime.stop();
  return 0;
}
