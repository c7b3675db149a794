// mavi_bench_reprojection [--frames N] [--repeats N] [--view-width W] [--view-height H]
//                         [--paced-hz F]
//
// The cost of re-projecting one eye's view (reprojection.hpp): a 640 × 480 picture, pinhole (92°)
// or fisheye (equidistant, 183°, as params/robot.yaml's), turned into a pinhole view of 92° on
// W × H (640 × 480) by the rotations a head makes between capture and display (up to 10°, seeded;
// each frame its own picture). For each camera it prints, per implementation, the wall time and
// the process's CPU time (all its threads) per eye, medians over the repeats; the target is
// <= 1.5 ms per eye on one thread:
//   camera=<c> impl=opencv threads=1 ms_per_eye=<x> cpu_ms_per_eye=<x>
//   camera=<c> impl=opencv threads=<OpenCV's default> ms_per_eye=<x> cpu_ms_per_eye=<x>
//   camera=<c> impl=reference threads=1 ms_per_eye=<x> cpu_ms_per_eye=<x>
// and how far the OpenCV views are from the reference's (tools/reprojection_reference.hpp, the
// hand-written loop it replaced), over all frames:
//   camera=<c> mean_abs_diff_grey=<x> max_abs_diff_grey=<n> uncovered=<x> uncovered_reference=<x>
//   uncovered_max_diff=<x>
// Back to back, the calls keep OpenCV's worker threads busy; mavi::HeadsetView makes two (the
// eyes) per frame at its rate and sleeps in between, where idle workers may spin or sleep.
// --paced-hz F times that too, the OpenCV implementation only: an eye pair every 1/F s,
// ms_per_eye the wall time of the pairs' work alone, cpu_ms_per_eye everything the process
// spent, sleeping included, per eye:
//   camera=<c> impl=opencv threads=<n> paced_hz=<F> ms_per_eye=<x> cpu_ms_per_eye=<x>
#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mavi/cli/cli.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/reprojection.hpp"
#include "reprojection_reference.hpp"

namespace {

using namespace mavi::ptru;

// A world with detail at every scale a camera sees: a checkerboard of 4° squares, each with its
// own seeded colour, over a slow gradient, so that sampling errors show as they would on a scene.
std::array<std::uint8_t, 3> world_colour(const Vec3& d) {
  const double az = std::atan2(d[1], d[0]), el = std::atan2(d[2], std::hypot(d[0], d[1]));
  const double square = 4 * M_PI / 180;
  const auto i = static_cast<std::uint32_t>(std::floor(az / square) + 1000),
             j = static_cast<std::uint32_t>(std::floor(el / square) + 1000);
  std::uint32_t h = i * 73856093u ^ j * 19349663u;  // the square's own colour, deterministic
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  std::array<std::uint8_t, 3> c;
  for (int k = 0; k < 3; ++k) {
    const double base = 100 + 60 * std::sin(2 * az + k) + 40 * std::cos(3 * el - k);
    c[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(
        std::clamp(base + static_cast<double>((h >> (8 * k)) & 63) - 32, 0.0, 255.0));
  }
  return c;
}

std::vector<std::uint8_t> picture(const Intrinsics& k, const Eigen::Quaterniond& head) {
  return reference::render_world(k, head, world_colour);
}

struct Frame {
  Eigen::Quaterniond capture, display;
  std::vector<std::uint8_t> picture;
};

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

struct Timing {
  std::vector<double> wall, cpu;  // per repeat, ms per eye
};

template <typename Reproject>
void time_frames(const std::vector<Frame>& frames, const Intrinsics& cam, const Intrinsics& view,
                 Reproject reproject_eye, std::vector<std::uint8_t>& out, Timing& timing) {
  const double cpu0 = cpu_ms();
  const auto start = std::chrono::steady_clock::now();
  for (const Frame& f : frames) reproject_eye(f.picture, cam, f.capture, f.display, view, out);
  const double wall =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto n = static_cast<double>(frames.size());
  timing.wall.push_back(wall / n);
  timing.cpu.push_back((cpu_ms() - cpu0) / n);
}

// As the component calls it: both eyes of a frame (two pictures, one turn), then a sleep until the
// next frame is due.
void time_paced(const std::vector<Frame>& frames, const Intrinsics& cam, const Intrinsics& view,
                double hz, std::vector<std::uint8_t>& out, Timing& timing) {
  using Clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1 / hz));
  const double cpu0 = cpu_ms();
  double busy = 0;
  auto next = Clock::now();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const auto start = Clock::now();
    mavi::ptru::reproject(f.picture, cam, f.capture, f.display, view, out);
    mavi::ptru::reproject(frames[(i + 1) % frames.size()].picture, cam, f.capture, f.display, view,
                          out);
    busy += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    next += period;
    std::this_thread::sleep_until(next);
  }
  const auto eyes = 2.0 * static_cast<double>(frames.size());
  timing.wall.push_back(busy / eyes);
  timing.cpu.push_back((cpu_ms() - cpu0) / eyes);
}

void print_timing(const char* camera, const char* impl, int threads, const Timing& t,
                  double paced_hz = 0) {
  char paced[32] = "";
  if (paced_hz > 0) std::snprintf(paced, sizeof paced, " paced_hz=%g", paced_hz);
  std::printf("camera=%s impl=%s threads=%d%s ms_per_eye=%.3f cpu_ms_per_eye=%.3f\n", camera, impl,
              threads, paced, median(t.wall), median(t.cpu));
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 30, repeats = 5, view_width = 640, view_height = 480;
  double paced_hz = 0;
  CLI::App app(
      "Times the re-projection of one eye's view (640 x 480 picture, pinhole and fisheye, into a "
      "pinhole view of 92 deg) by head rotations of up to 10 deg: OpenCV's on one thread and on "
      "its default threads, and the hand-written reference; prints ms_per_eye and cpu_ms_per_eye "
      "(medians over the repeats; target <= 1.5 ms on one thread) and the views' difference from "
      "the reference's.",
      "mavi_bench_reprojection");
  mavi::cli::add_number(app, "--frames", frames, mavi::cli::Interval::closed(1, 100000),
                        "rotations per repeat");
  mavi::cli::add_number(app, "--repeats", repeats, mavi::cli::Interval::closed(1, 1000),
                        "repeats (the figures are their medians)");
  mavi::cli::add_number(app, "--view-width", view_width, mavi::cli::Interval::closed(1, 16384),
                        "the view's width, px");
  mavi::cli::add_number(app, "--view-height", view_height, mavi::cli::Interval::closed(1, 16384),
                        "the view's height, px");
  mavi::cli::add_number(app, "--paced-hz", paced_hz, mavi::cli::Interval::closed(0, 1000),
                        "also time eye pairs paced at this rate, as the component makes them "
                        "(0: not)");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  const int default_threads = cv::getNumThreads();
  const Intrinsics view = Intrinsics::pinhole(view_width, view_height, 1.6);
  Intrinsics fisheye;
  fisheye.width = 640;
  fisheye.height = 480;
  fisheye.fx = fisheye.fy = 320 / (3.2 / 2);
  fisheye.cx = 319.5;
  fisheye.cy = 239.5;
  fisheye.fisheye = true;
  std::printf("view_width=%d view_height=%d frames=%d repeats=%d opencv_threads=%d\n", view_width,
              view_height, frames, repeats, default_threads);
  for (const Intrinsics& cam : {Intrinsics::pinhole(640, 480, 1.6), fisheye}) {
    const char* name = cam.fisheye ? "fisheye" : "pinhole";
    // Seeded head orientations and the turns between capture and display.
    std::mt19937 rng(18);
    std::uniform_real_distribution<double> pan(-0.6, 0.6), tilt(-0.3, 0.3), roll(-0.1, 0.1),
        turn(-0.1, 0.1);
    std::vector<Frame> set;
    for (int i = 0; i < frames; ++i) {
      Frame f;
      f.capture = orientation_of({pan(rng), tilt(rng), roll(rng)});
      f.display = f.capture * exp_map({turn(rng) / 3, turn(rng), turn(rng)});
      f.picture = picture(cam, f.capture);
      set.push_back(std::move(f));
    }
    std::vector<std::uint8_t> out;
    Timing single, parallel, reference;
    for (int r = 0; r < repeats; ++r) {
      cv::setNumThreads(1);
      time_frames(set, cam, view, mavi::ptru::reproject, out, single);
      cv::setNumThreads(default_threads);
      time_frames(set, cam, view, mavi::ptru::reproject, out, parallel);
      time_frames(set, cam, view, mavi::ptru::reference::reproject, out, reference);
    }
    print_timing(name, "opencv", 1, single);
    print_timing(name, "opencv", default_threads, parallel);
    print_timing(name, "reference", 1, reference);
    if (paced_hz > 0) {
      Timing paced_single, paced_parallel;
      for (int r = 0; r < repeats; ++r) {
        cv::setNumThreads(1);
        time_paced(set, cam, view, paced_hz, out, paced_single);
        cv::setNumThreads(default_threads);
        time_paced(set, cam, view, paced_hz, out, paced_parallel);
      }
      print_timing(name, "opencv", 1, paced_single, paced_hz);
      print_timing(name, "opencv", default_threads, paced_parallel, paced_hz);
    }
    double sum = 0, uncovered = 0, uncovered_reference = 0, uncovered_diff = 0;
    int worst = 0;
    std::size_t bytes = 0;
    std::vector<std::uint8_t> expected;
    for (const Frame& f : set) {
      const double a = mavi::ptru::reproject(f.picture, cam, f.capture, f.display, view, out);
      const double b =
          mavi::ptru::reference::reproject(f.picture, cam, f.capture, f.display, view, expected);
      uncovered += a / frames;
      uncovered_reference += b / frames;
      uncovered_diff = std::max(uncovered_diff, std::fabs(a - b));
      for (std::size_t i = 0; i < out.size(); ++i) {
        const int d = std::abs(int(out[i]) - int(expected[i]));
        sum += d;
        worst = std::max(worst, d);
      }
      bytes += out.size();
    }
    std::printf(
        "camera=%s mean_abs_diff_grey=%.3f max_abs_diff_grey=%d uncovered=%.4f "
        "uncovered_reference=%.4f uncovered_max_diff=%.5f\n",
        name, sum / static_cast<double>(bytes), worst, uncovered, uncovered_reference,
        uncovered_diff);
  }
  return 0;
}
