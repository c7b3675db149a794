// mavi_bench_jpeg [--frames N] [--pictures P] [--repeats R] [--quality Q] [--synthetic]
//
// JPEG for the stereo topics, libturbojpeg (mavi_jpeg) against the OpenCV path it replaced, on
// P distinct 640 × 480 pictures of the simulated flat (the simulator's StereoRenderer, a head
// panning across it; --synthetic: mavi_jpeg's seeded test pictures instead), in one run. Each
// repeat runs both codecs over the same N frames (the pictures in turn), one after the other; the
// times are the medians over the repeats:
//   codec=turbojpeg|opencv encode_ms=<per frame> decode_ms=<per frame> bytes_per_frame=<mean>
//     mad=<mean abs diff of the round trip, levels> {encode,decode}_mallocs_per_frame=<x>
//     {encode,decode}_malloc_kb_per_frame=<what the heap handed out, kB>
// OpenCV's path is the one StereoPublisher and HeadsetView had: cvtColor RGB->BGR + imencode into
// a fresh vector, and imdecode + cvtColor BGR->RGB + a copy into a fresh vector. mavi_jpeg's
// decode mallocs are libjpeg's own working memory for each picture (its pools, freed at the
// picture's end); its encode's are the message's vector. Then the steady state of mavi_jpeg's
// decode into one kept buffer (as HeadsetView does):
//   steady_decode_frames=<N> steady_decode_new_calls=<operator new calls> decode_buffer_moved=<0|1>
// both must be 0 (exit 1 otherwise). The target: encode_ms <= 3 for turbojpeg.
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "mavi/cli/cli.hpp"
#include "mavi/codec/jpeg_decoder.hpp"
#include "mavi/codec/jpeg_encoder.hpp"
#include "mavi/codec/testing/test_picture.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/stereo_renderer.hpp"
#include "mavi/sim/world_regions.hpp"

// Allocation counters: every operator new of the program, and every malloc (glibc's own entry
// points underneath, so nothing else changes).
namespace {
std::atomic<long> g_news{0}, g_mallocs{0}, g_malloc_bytes{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  g_malloc_bytes.fetch_add(static_cast<long>(n), std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  g_malloc_bytes.fetch_add(static_cast<long>(n * size), std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  g_malloc_bytes.fetch_add(static_cast<long>(n), std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

namespace codec = mavi::codec;
using Clock = std::chrono::steady_clock;
using Bytes = std::vector<std::uint8_t>;

double ms_since(Clock::time_point start, int frames) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count() / frames;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct Figures {
  double encode_ms = 0, decode_ms = 0, bytes = 0, mad = 0;
  double encode_mallocs = 0, encode_kb = 0, decode_mallocs = 0, decode_kb = 0;  // per frame
};

// What the heap gave between a snapshot and now, per frame.
struct HeapSnapshot {
  long mallocs = g_mallocs.load(), bytes = g_malloc_bytes.load();
  void since(int frames, double& mallocs_per_frame, double& kb_per_frame) const {
    mallocs_per_frame = static_cast<double>(g_mallocs.load() - mallocs) / frames;
    kb_per_frame = static_cast<double>(g_malloc_bytes.load() - bytes) / 1024.0 / frames;
  }
};

// The round trip's error on every tenth frame, and the mean JPEG size.
void finish(const std::vector<Bytes>& frames, const std::vector<Bytes>& jpegs,
            const std::vector<Bytes>& decoded, Figures& f) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    f.mad += codec::testing::mean_abs_diff(frames[i], decoded[i]);
    f.bytes += static_cast<double>(jpegs[i].size());
  }
  f.mad /= static_cast<double>(frames.size());
  f.bytes /= static_cast<double>(frames.size());
}

// One pass of mavi_jpeg over `n` frames (the distinct ones in turn): one encoder into each
// message's fresh vector, one decoder into one kept picture buffer (HeadsetView's spare).
Figures run_turbojpeg(const std::vector<Bytes>& frames, int n, int width, int height, int quality) {
  codec::JpegEncoder encoder({.quality = quality});
  codec::JpegDecoder decoder;
  const std::size_t m = frames.size();
  std::vector<Bytes> jpegs(m), decoded(m);
  Figures f;
  HeapSnapshot heap;
  auto start = Clock::now();
  for (int i = 0; i < n; ++i) {
    Bytes message;  // a fresh CompressedImage's data
    if (!encoder.encode(frames[i % m], width, height, message)) std::abort();
    jpegs[i % m] = std::move(message);
  }
  f.encode_ms = ms_since(start, n);
  heap.since(n, f.encode_mallocs, f.encode_kb);
  Bytes rgb;
  heap = HeapSnapshot();
  start = Clock::now();
  for (int i = 0; i < n; ++i)
    if (!decoder.decode(jpegs[i % m], rgb)) std::abort();
  f.decode_ms = ms_since(start, n);
  heap.since(n, f.decode_mallocs, f.decode_kb);
  for (std::size_t i = 0; i < m; ++i)
    if (!decoder.decode(jpegs[i], decoded[i])) std::abort();
  finish(frames, jpegs, decoded, f);
  return f;
}

// The path StereoPublisher and HeadsetView had before mavi_jpeg.
Figures run_opencv(const std::vector<Bytes>& frames, int n, int width, int height, int quality) {
  const std::size_t m = frames.size();
  std::vector<Bytes> jpegs(m), decoded(m);
  const auto decode = [](const Bytes& jpeg) {
    const cv::Mat bgr = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    if (bgr.empty()) std::abort();
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return Bytes(rgb.data, rgb.data + rgb.total() * 3);
  };
  Figures f;
  HeapSnapshot heap;
  auto start = Clock::now();
  for (int i = 0; i < n; ++i) {
    const Bytes& frame = frames[i % m];
    cv::Mat rgb(height, width, CV_8UC3, const_cast<std::uint8_t*>(frame.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    Bytes bytes;
    cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
    jpegs[i % m] = std::move(bytes);
  }
  f.encode_ms = ms_since(start, n);
  heap.since(n, f.encode_mallocs, f.encode_kb);
  heap = HeapSnapshot();
  start = Clock::now();
  for (int i = 0; i < n; ++i) {
    const Bytes picture = decode(jpegs[i % m]);  // HeadsetView's per-frame vector
    if (picture.size() != frames[i % m].size()) std::abort();
  }
  f.decode_ms = ms_since(start, n);
  heap.since(n, f.decode_mallocs, f.decode_kb);
  for (std::size_t i = 0; i < m; ++i) decoded[i] = decode(jpegs[i]);
  finish(frames, jpegs, decoded, f);
  return f;
}

// Distinct pictures of the flat from a head panning across it.
std::vector<Bytes> rendered(int count, int& width, int& height) {
  using namespace mavi::sim;
  const std::string world = mavi::find_params_file("worlds/flat.yaml", "world");
  const OccupancyMap map = OccupancyMap::load(world);
  const CameraModel camera;
  StereoRenderer renderer(map, {}, camera, 0.06, load_world_regions(world));
  width = camera.width;
  height = camera.height;
  std::vector<Bytes> frames;
  RgbImage left, right;
  const int distinct = std::min(count, 30);
  for (int i = 0; i < distinct; ++i) {
    renderer.render(head_pose(3.0, 9.5, 0.3, {0.05, 0, 1.3}, -1.0 + 2.0 * i / distinct, 0.1, 0.0),
                    left, right);
    frames.push_back(left.data);
  }
  for (int i = distinct; i < count; ++i)
    frames.push_back(frames[static_cast<std::size_t>(i % distinct)]);
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  int frames_n = 300, pictures = 30, repeats = 5, quality = 80;
  bool synthetic = false;
  CLI::App app(
      "JPEG encode and decode of 640 x 480 pictures, libturbojpeg (mavi_jpeg) against OpenCV's "
      "imencode/imdecode with cvtColor, in one run; prints ms per frame, bytes per frame, the "
      "heap's work per frame and the round trip's mean abs diff for each, then checks that "
      "mavi_jpeg's steady-state decode allocates nothing.",
      "mavi_bench_jpeg");
  mavi::cli::add_number(app, "--frames", frames_n, mavi::cli::Interval::closed(10, 100000),
                        "frames per repeat");
  mavi::cli::add_number(app, "--pictures", pictures, mavi::cli::Interval::closed(1, 300),
                        "distinct pictures, taken in turn");
  mavi::cli::add_number(app, "--repeats", repeats, mavi::cli::Interval::closed(1, 1000),
                        "repeats (the times are their medians)");
  mavi::cli::add_number(app, "--quality", quality, mavi::cli::Interval::closed(1, 100),
                        "JPEG quality (the camera driver's default is 80)");
  app.add_flag("--synthetic", synthetic,
               "mavi_jpeg's seeded test picture instead of the simulator's rendering");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

  int width = 640, height = 480;
  std::vector<Bytes> frames;
  if (synthetic) {
    for (int i = 0; i < pictures; ++i)
      frames.push_back(
          codec::testing::test_picture(width, height, static_cast<std::uint32_t>(i + 1)));
  } else {
    frames = rendered(pictures, width, height);
  }
  std::printf("picture=%s width=%d height=%d quality=%d frames=%d pictures=%d repeats=%d\n",
              synthetic ? "synthetic" : "rendered", width, height, quality, frames_n, pictures,
              repeats);

  std::vector<Figures> turbo, cv;
  run_turbojpeg(frames, frames_n, width, height, quality);  // warm-up: caches, the heap
  run_opencv(frames, frames_n, width, height, quality);
  for (int r = 0; r < repeats; ++r) {
    // In turn, starting with each alternately, so that neither always runs on a warmer machine.
    if (r % 2 == 0) {
      turbo.push_back(run_turbojpeg(frames, frames_n, width, height, quality));
      cv.push_back(run_opencv(frames, frames_n, width, height, quality));
    } else {
      cv.push_back(run_opencv(frames, frames_n, width, height, quality));
      turbo.push_back(run_turbojpeg(frames, frames_n, width, height, quality));
    }
  }
  const auto print = [](const char* name, const std::vector<Figures>& runs) {
    std::vector<double> e, d;
    for (const Figures& f : runs) {
      e.push_back(f.encode_ms);
      d.push_back(f.decode_ms);
    }
    const Figures& f = runs.front();  // sizes, errors and heap counts are the same every repeat
    std::printf(
        "codec=%s encode_ms=%.3f decode_ms=%.3f bytes_per_frame=%.0f mad=%.3f "
        "encode_mallocs_per_frame=%.1f encode_malloc_kb_per_frame=%.0f "
        "decode_mallocs_per_frame=%.1f decode_malloc_kb_per_frame=%.0f\n",
        name, median(e), median(d), f.bytes, f.mad, f.encode_mallocs, f.encode_kb, f.decode_mallocs,
        f.decode_kb);
    return std::pair(median(e), median(d));
  };
  const auto [te, td] = print("turbojpeg", turbo);
  const auto [ce, cd] = print("opencv", cv);
  std::printf(
      "encode_speedup=%.2f decode_speedup=%.2f encode_target_ms=3 encode_within_target=%d\n",
      ce / te, cd / td, te <= 3.0 ? 1 : 0);

  // The steady state: one decoder, one kept buffer, every frame decoded into it.
  codec::JpegEncoder encoder({.quality = quality});
  codec::JpegDecoder decoder;
  std::vector<Bytes> jpegs(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (!encoder.encode(frames[i], width, height, jpegs[i])) return 1;
  Bytes rgb;
  if (!decoder.decode(jpegs[0], rgb)) return 1;
  const std::uint8_t* storage = rgb.data();
  const std::size_t capacity = rgb.capacity();
  const long news = g_news.load();
  bool ok = true;
  for (int i = 0; i < frames_n; ++i) ok = ok && decoder.decode(jpegs[i % jpegs.size()], rgb);
  const long steady_news = g_news.load() - news;
  const bool moved = rgb.data() != storage || rgb.capacity() != capacity;
  std::printf("steady_decode_frames=%d steady_decode_new_calls=%ld decode_buffer_moved=%d\n",
              frames_n, steady_news, moved ? 1 : 0);
  if (!ok || steady_news != 0 || moved) {
    std::fprintf(stderr, "mavi_bench_jpeg: the steady-state decode allocated or failed\n");
    return 1;
  }
  return 0;
}
