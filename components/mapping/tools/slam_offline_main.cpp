// mavi_slam_offline: runs the SLAM over a CARMEN log, writes the map and the trajectory, and
// scores the trajectory on the Kümmerle et al. (2009) relations when given them.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "mavi/cli/cli.hpp"
#include "mavi/mapping/carmen_log.hpp"
#include "mavi/mapping/rbpf_slam.hpp"
#include "mavi/mapping/relation_metric.hpp"
#include "mavi/mapping/slam_params_io.hpp"

using namespace mavi;
using namespace mavi::mapping;

namespace {

void write_map_png(const OccupancyGrid& grid, const std::vector<Pose2D>& path_drawn,
                   const std::string& path) {
  // map_server's colours: occupied black, free white, unknown grey; the image's top row is the
  // map's highest y.
  cv::Mat image(grid.height, grid.width, CV_8UC1);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x) {
      const int v = grid.at(x, y);
      image.at<unsigned char>(grid.height - 1 - y, x) = v < 0 ? 205 : v >= 50 ? 0 : 254;
    }
  if (!path_drawn.empty()) {
    // The trajectory over the map, its colour going from blue (start) to red (end).
    cv::Mat colour;
    cv::cvtColor(image, colour, cv::COLOR_GRAY2BGR);
    auto pixel = [&](const Pose2D& p) {
      return cv::Point(static_cast<int>((p.x - grid.origin_x) / grid.resolution),
                       grid.height - 1 - static_cast<int>((p.y - grid.origin_y) / grid.resolution));
    };
    for (std::size_t i = 1; i < path_drawn.size(); ++i) {
      const double f = static_cast<double>(i) / static_cast<double>(path_drawn.size());
      cv::line(colour, pixel(path_drawn[i - 1]), pixel(path_drawn[i]),
               cv::Scalar(255 * (1 - f), 0, 255 * f), 1, cv::LINE_AA);
    }
    image = colour;
  }
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the map");
}

void progress(std::size_t done, std::size_t total) {
  const int width = 40, filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu scans", filled,
               "########################################", width - filled, "", done, total);
  if (done == total) std::fputc('\n', stderr);
}

}  // namespace

int main(int argc, char** argv) {
  using mavi::cli::Interval;
  std::string log_path, relations_path, map_out, traj_out;
  SlamParams params;
  std::uint64_t seed = 1;
  int threads = static_cast<int>(std::max(1u, std::min(std::thread::hardware_concurrency(), 8u)));
  bool quiet = false, draw_trajectory = false;
  std::vector<std::string> settings;
  CLI::App app(
      "Runs the SLAM over a CARMEN log, writes the map and the trajectory, and scores the "
      "trajectory on the Kuemmerle et al. (2009) relations when given them.",
      "mavi_slam_offline");
  app.add_option("--log", log_path, "the CARMEN log (.clf)")->required();
  app.add_option("--relations", relations_path, "the relations to score the trajectory on");
  mavi::cli::add_number(app, "--particles", params.particles, Interval::closed(1, 10000),
                        "particles of the filter");
  mavi::cli::add_number(app, "--seed", seed, Interval::any(), "the filter's seed");
  mavi::cli::add_number(app, "--threads", threads, Interval::closed(1, 64),
                        "threads of the filter (default: the cores, at most 8)");
  app.add_option("--map-out", map_out, "write the map here (PNG, map_server's colours)");
  app.add_option("--traj-out", traj_out, "write the trajectory here (stamp x y theta per line)");
  app.add_option("--set", settings,
                 "change a SLAM parameter for experiments (repeatable); the defaults are the ones "
                 "measured in README")
      ->type_name("NAME=VALUE");
  app.add_flag("--draw-trajectory", draw_trajectory, "draw the trajectory over the map");
  app.add_flag("--quiet", quiet, "no progress bar");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  for (const std::string& setting : settings) {
    const auto eq = setting.find('=');
    if (eq == std::string::npos)
      return mavi::cli::usage_error(app, "--set: '" + setting + "' is not NAME=VALUE");
    try {
      set_slam_param(params, setting.substr(0, eq), setting.substr(eq + 1));
    } catch (const std::invalid_argument& e) {
      return mavi::cli::usage_error(app, std::string("--set: ") + e.what());
    }
  }

  try {
    const auto start = std::chrono::steady_clock::now();
    const CarmenLog log = read_carmen_log(log_path);
    if (log.scans.empty()) throw std::runtime_error(log_path + ": no laser scans");
    std::vector<Relation> relations;
    if (!relations_path.empty()) relations = read_relations(relations_path);

    RbpfSlam slam(params, seed, threads);
    const bool bar = !quiet && isatty(STDERR_FILENO);
    const std::size_t total = log.scans.size();
    double first = log.scans.front().stamp, last = first;
    ScanInput input;
    for (std::size_t i = 0; i < total; ++i) {
      const LaserReading& r = log.scans[i];
      first = std::min(first, r.stamp), last = std::max(last, r.stamp);
      input.stamp = r.stamp;
      input.odom = r.odom;
      input.laser_offset = r.laser_offset;
      input.angle_min = r.angle_min;
      input.angle_increment = r.angle_increment;
      input.max_range = r.max_range;
      input.ranges = r.ranges;
      try {
        slam.add_scan(input);
      } catch (const std::invalid_argument& e) {
        std::cerr << "\n" << log_path << ":" << r.line << ": " << e.what() << " (skipped)\n";
      }
      if (bar && (i % 100 == 0 || i + 1 == total)) progress(i + 1, total);
    }
    const std::vector<Pose2D> poses = slam.trajectory();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::vector<StampedPose> trajectory;
    trajectory.reserve(poses.size());
    for (std::size_t i = 0; i < poses.size() && i < total; ++i)
      trajectory.push_back({log.scans[i].stamp, poses[i]});
    if (!traj_out.empty()) {
      std::ofstream out(traj_out);
      if (!out) throw std::runtime_error(traj_out + ": cannot write the trajectory");
      out.precision(17);
      for (const StampedPose& p : trajectory)
        out << p.stamp << ' ' << p.pose.x << ' ' << p.pose.y << ' ' << p.pose.yaw << '\n';
    }
    if (!map_out.empty())
      write_map_png(slam.map(), draw_trajectory ? poses : std::vector<Pose2D>{}, map_out);

    rusage usage_now{};
    getrusage(RUSAGE_SELF, &usage_now);
    const SlamStats& stats = slam.stats();
    std::printf(
        "updates=%zu resamples=%zu rejected_matches=%zu odometry_corrected=%zu "
        "odometry_rejected=%zu particles=%d threads=%d wall_s=%.2f peak_rss_mb=%.1f\n",
        stats.updates, stats.resamples, stats.rejected_matches, stats.odometry_corrected,
        stats.odometry_rejected, params.particles, threads, wall, usage_now.ru_maxrss / 1024.0);
    const double realtime = (last - first) / wall;
    if (!relations.empty()) {
      const RelationError e = relation_error(trajectory, relations);
      if (e.unmatched > 0)
        std::fprintf(stderr, "%zu of %zu relations matched no laser stamp\n", e.unmatched,
                     relations.size());
      std::printf(
          "trans_mean_m=%.4f trans_std_m=%.4f rot_mean_deg=%.3f rot_std_deg=%.3f "
          "realtime_factor=%.1f scans=%zu\n",
          e.trans_mean_m, e.trans_std_m, e.rot_mean_deg, e.rot_std_deg, realtime, total);
    } else {
      std::printf("realtime_factor=%.1f scans=%zu\n", realtime, total);
    }
  } catch (const std::exception& e) {
    std::cerr << "mavi_slam_offline: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
