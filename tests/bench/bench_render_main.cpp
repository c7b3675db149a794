// mavi_bench_render [--pairs N] [--fisheye] [--png PATH]
//
// Renders N stereo pairs (640 × 480 each) of the default flat from a head that pans across it, on
// one thread, and prints `render_ms_per_pair=<x>` (the frame budget at 30 Hz is 33 ms). --png
// writes the last pair side by side, to look at.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "mavi/cli/cli.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/stereo_renderer.hpp"
#include "mavi/sim/world_regions.hpp"

int main(int argc, char** argv) {
  int pairs = 200;
  bool fisheye = false;
  std::string png;
  CLI::App app(
      "Renders stereo pairs (640 x 480 each) of the default flat from a head that pans across it, "
      "on one thread, and prints render_ms_per_pair (the frame budget at 30 Hz is 33 ms).",
      "mavi_bench_render");
  mavi::cli::add_number(app, "--pairs", pairs, mavi::cli::Interval::closed(1, 1000000),
                        "stereo pairs to render");
  app.add_flag("--fisheye", fisheye, "fisheye cameras (185 deg), else pinhole");
  app.add_option("--png", png, "write the last pair side by side here");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  using namespace mavi::sim;
  const std::string world = mavi::find_params_file("worlds/flat.yaml", "world");
  const OccupancyMap map = OccupancyMap::load(world);
  CameraModel camera;
  if (fisheye) {
    camera.kind = CameraModel::Kind::kFisheye;
    camera.horizontal_fov = 185 * M_PI / 180;
  }
  StereoRenderer renderer(map, {}, camera, 0.06, load_world_regions(world));
  RgbImage left, right;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < pairs; ++i) {
    const double pan = -1.0 + 2.0 * i / pairs;
    renderer.render(head_pose(3.0, 9.5, 0.3, {0.05, 0, 1.3}, pan, 0.1, 0.0), left, right);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      pairs;
  std::printf("camera=%s width=%d height=%d pairs=%d render_ms_per_pair=%.2f\n",
              fisheye ? "fisheye" : "pinhole", camera.width, camera.height, pairs, ms);
  if (!png.empty()) {
    cv::Mat side(camera.height, 2 * camera.width, CV_8UC3);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        for (int k = 0; k < 3; ++k) {
          side.at<cv::Vec3b>(v, u)[2 - k] =
              left.data[(static_cast<std::size_t>(v) * camera.width + u) * 3 + k];
          side.at<cv::Vec3b>(v, u + camera.width)[2 - k] =
              right.data[(static_cast<std::size_t>(v) * camera.width + u) * 3 + k];
        }
      }
    }
    if (!cv::imwrite(png, side)) {
      std::fprintf(stderr, "mavi_bench_render: cannot write %s\n", png.c_str());
      return 1;
    }
  }
  return 0;
}
