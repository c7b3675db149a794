// mavi_bench_station [--seconds S] [--rate-hz R] [--quality Q] [--pictures P]
//
// mavi::OperatorStation streaming the stereo pair to one page, as `make run` has it: two rgb8
// 640 × 480 streams (stereo/{left,right}/image_raw, pictures of the simulated flat rendered by the
// simulator's StereoRenderer, a head panning across it, so the JPEG works on real pictures) at R Hz
// into the station, in one process on the system clock, and a WebSocket page on loopback that
// watches both and reads every frame it gets. The figures, as key=value lines:
//   encode_ms=<median over the seconds of the station's mean encode per frame (its diagnostics)>
//   frames_per_s=<frames the page got per stream per second> bytes_per_frame=<mean>
//   latency_ms_p50=, latency_ms_p95=<capture stamp to the page's receipt, both on this clock>
//   station_cpu_percent=<the station's two threads (its executor and its network thread), % of
//   one core> station_executor_cpu_percent=, station_net_cpu_percent=
//   feed_cpu_percent=, page_cpu_percent=<what the bench's picture feed and page cost, apart>
// Per-thread CPU from /proc/self/task/<tid>/stat (utime + stime) over the measured seconds, the
// first second left out (start-up). The issue's target: station_cpu_percent <= 25.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mavi/cli/cli.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/stereo_renderer.hpp"
#include "mavi/sim/world_regions.hpp"
#include "mavi/station/binary_frame.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "ws_test_client.hpp"

namespace {

using Steady = std::chrono::steady_clock;
const std::string kToken = "benchbenchbenchbenchbenchbench00";

// CPU seconds of each thread of this process, by name.
std::map<std::string, double> thread_cpu() {
  std::map<std::string, double> out;
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    std::getline(comm, name);
    std::ifstream stat(task.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    // Fields after the name in parentheses (which may hold blanks): state is field 3, utime 14,
    // stime 15.
    const std::size_t close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 2));
    std::vector<std::string> f;
    for (std::string w; rest >> w;) f.push_back(w);
    if (f.size() < 13) continue;
    out[name] += (std::stod(f[11]) + std::stod(f[12])) / tick;
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

std::vector<std::vector<std::uint8_t>> rendered(int count, bool right) {
  using namespace mavi::sim;
  const std::string world = mavi::find_params_file("worlds/flat.yaml", "world");
  const OccupancyMap map = OccupancyMap::load(world);
  const CameraModel camera;
  StereoRenderer renderer(map, {}, camera, 0.06, load_world_regions(world));
  std::vector<std::vector<std::uint8_t>> frames;
  RgbImage l, r;
  for (int i = 0; i < count; ++i) {
    renderer.render(head_pose(3.0, 9.5, 0.3, {0.05, 0, 1.3}, -1.0 + 2.0 * i / count, 0.1, 0.0), l,
                    r);
    frames.push_back(right ? r.data : l.data);
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10, rate_hz = 30;
  int quality = 80, pictures = 30;
  CLI::App app(
      "mavi::OperatorStation streaming two 640 x 480 rgb8 streams at --rate-hz to one WebSocket "
      "page on loopback; prints the JPEG encode per frame inside the station, the frames the page "
      "got, capture-to-receipt latency and the CPU of the station's threads.",
      "mavi_bench_station");
  mavi::cli::add_number(app, "--seconds", seconds, mavi::cli::Interval::closed(2, 3600),
                        "measured seconds (after one of warm-up)");
  mavi::cli::add_number(app, "--rate-hz", rate_hz, mavi::cli::Interval::closed(1, 120),
                        "pictures per second per stream");
  mavi::cli::add_number(app, "--quality", quality, mavi::cli::Interval::closed(1, 100),
                        "the station's jpeg_quality");
  mavi::cli::add_number(app, "--pictures", pictures, mavi::cli::Interval::closed(1, 300),
                        "distinct pictures per stream, taken in turn");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

  const auto left = rendered(pictures, false), right = rendered(pictures, true);
  using namespace mavi;
  RuntimeOptions options;
  options.process_name = "mavi_bench_station";
  options.enable_dds = false;
  options.clock = std::make_shared<SystemClock>();
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const auto& schema = ComponentRegistry::instance().get("mavi::OperatorStation").description;
  runtime.add_component(
      "mavi::OperatorStation", "station",
      Parameters(
          schema.parameters,
          {{"port", std::int64_t{0}}, {"token", kToken}, {"jpeg_quality", std::int64_t{quality}}},
          "mavi_bench_station"));
  ComponentContext& feed = runtime.create_context("feed");
  const auto left_pub =
      feed.create_publisher<sensor_msgs::msg::Image>("stereo/left/image_raw", Qos::sensor_data());
  const auto right_pub =
      feed.create_publisher<sensor_msgs::msg::Image>("stereo/right/image_raw", Qos::sensor_data());
  std::size_t next = 0;
  feed.create_timer(from_seconds(1.0 / rate_hz), [&] {
    const Time now = feed.now();
    for (const bool is_right : {false, true}) {
      auto m = std::make_unique<sensor_msgs::msg::Image>();
      stamp(m->header(), now, is_right ? "stereo_right_optical" : "stereo_left_optical");
      m->width(640);
      m->height(480);
      m->encoding("rgb8");
      m->step(640 * 3);
      m->data((is_right ? right : left)[next % left.size()]);
      (is_right ? right_pub : left_pub)->publish(std::move(m));
    }
    ++next;
  });
  runtime.start();
  const ComponentContext* station = nullptr;
  for (const ComponentContext* c : runtime.contexts())
    if (c->name() == "station") station = c;
  const auto value = [&](const std::string& key) {
    const auto r = station->diagnostics().report();
    const auto it = r.values.find(key);
    return it == r.values.end() ? std::string() : it->second;
  };
  const auto port = static_cast<std::uint16_t>(std::stod(value("port")));

  // The page, on this (main) thread: it watches both streams and reads everything.
  std::vector<double> latency_ms;
  std::map<std::string, long> frames;
  double bytes = 0;
  std::map<std::string, double> cpu0, cpu1;
  std::vector<double> encode_ms;
  Steady::time_point measure_from{}, measure_to{};
  std::thread page_thread([&] {
    pthread_setname_np(pthread_self(), "page");
    station::testing::WsClient page;
    if (page.connect(port, "/ws?token=" + kToken) != 101) {
      std::fprintf(stderr, "mavi_bench_station: the page cannot connect\n");
      std::exit(1);
    }
    page.send_text(R"({"type":"video","streams":["stereo/left","stereo/right"]})");
    const auto start = Steady::now();
    measure_from = start + std::chrono::seconds(1);
    measure_to = measure_from + std::chrono::duration_cast<Steady::duration>(
                                    std::chrono::duration<double>(seconds));
    bool measuring = false;
    auto next_second = measure_from + std::chrono::seconds(1);
    while (Steady::now() < measure_to) {
      if (!measuring && Steady::now() >= measure_from) {
        cpu0 = thread_cpu();
        measuring = true;
      }
      if (measuring && Steady::now() >= next_second) {
        if (const std::string e = value("encode_ms"); !e.empty()) encode_ms.push_back(std::stod(e));
        next_second += std::chrono::seconds(1);
      }
      const auto m = page.read(std::chrono::milliseconds(100));
      if (!m || !m->binary) continue;
      const double received = to_seconds(runtime.clock().now().time_since_epoch());
      const std::vector<std::uint8_t> data(m->data.begin(), m->data.end());
      const auto f = station::decode_frame(data);
      if (!f || f->kind != 1 || !measuring) continue;
      const auto meta = nlohmann::json::parse(f->meta);
      ++frames[meta.at("stream").get<std::string>()];
      bytes += static_cast<double>(f->payload.size());
      latency_ms.push_back(1000 * (received - meta.at("stamp").get<double>()));
    }
    cpu1 = thread_cpu();
  });
  page_thread.join();
  runtime.stop();

  const auto used = [&](const std::string& name) {
    return 100 * (cpu1[name] - cpu0[name]) / seconds;
  };
  const double executor = used("station"), net = used("station_net");
  long total = 0;
  for (const auto& [stream, n] : frames) total += n;
  std::printf("width=640 height=480 streams=2 rate_hz=%g quality=%d seconds=%g\n", rate_hz, quality,
              seconds);
  std::printf("encode_ms=%.2f\n", percentile(encode_ms, 0.5));
  std::printf("frames_per_s=%.1f bytes_per_frame=%.0f\n", static_cast<double>(total) / 2 / seconds,
              total ? bytes / static_cast<double>(total) : 0);
  std::printf("latency_ms_p50=%.1f latency_ms_p95=%.1f\n", percentile(latency_ms, 0.5),
              percentile(latency_ms, 0.95));
  std::printf(
      "station_cpu_percent=%.1f station_executor_cpu_percent=%.1f "
      "station_net_cpu_percent=%.1f\n",
      executor + net, executor, net);
  std::printf("feed_cpu_percent=%.1f page_cpu_percent=%.1f\n", used("feed"), used("page"));
  return 0;
}
