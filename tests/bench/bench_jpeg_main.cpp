// mavi_bench_jpeg [--frames N] [--pictures P] [--repeats R] [--quality Q] [--synthetic]
//
// JPEG for the stereo topics, libturbojpeg (mavi_jpeg) against the OpenCV path it replaced, on
// P distinct 640 × 480 pictures of the simulated flat (the simulator's StereoRenderer, a head
// panning across it; --synthetic: mavi_jpeg's seeded test pictures instead), in one run.
// OpenCV's path is the one StereoPublisher and HeadsetView had: cvtColor RGB->BGR + imencode into
// a fresh vector; imdecode + cvtColor BGR->RGB + a copy into a fresh vector. mavi_jpeg's is what
// they do now: encode into the message's fresh vector; decode into one kept buffer.
//
// The machine is shared: each frame is encoded (then decoded) by both, one right after the other
// (which first alternates), so that a burst of load falls on both alike, and the times are the
// medians of the R × N single-frame times:
//   codec=turbojpeg|opencv encode_ms=<median per frame> decode_ms=<median per frame>
//     bytes_per_frame=<mean> mad=<mean abs diff of the round trip, levels>
//     {encode,decode}_mallocs_per_frame=<malloc calls> {encode,decode}_malloc_kb_per_frame=<kB>
// (the heap's work in a separate pass: glibc's malloc wrapped and counted). mavi_jpeg's decode
// mallocs are libjpeg's own working memory for each picture (its pools, freed at the picture's
// end); its encode's are the message's vector and libjpeg's pools. Then the steady state of
// mavi_jpeg's decode into one kept buffer (HeadsetView's):
//   steady_decode_frames=<N> steady_decode_new_calls=<operator new calls> decode_buffer_moved=<0|1>
// both must be 0 (exit 1 otherwise). The target: turbojpeg's encode_ms <= 3.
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

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// One codec's way through a frame: encode into a fresh message vector, decode into its picture.
struct Path {
  virtual ~Path() = default;
  virtual Bytes encode(const Bytes& rgb, int width, int height, int quality) = 0;
  virtual void decode(const Bytes& jpeg, Bytes& picture) = 0;
};

// mavi_jpeg as StereoPublisher and HeadsetView use it: one encoder and one decoder kept, the
// decoded picture into the same buffer every frame.
struct Turbo : Path {
  codec::JpegEncoder encoder;
  codec::JpegDecoder decoder;
  Bytes encode(const Bytes& rgb, int width, int height, int quality) override {
    if (encoder.options().quality != quality) encoder.set_options({.quality = quality});
    Bytes message;
    if (!encoder.encode(rgb, width, height, message)) std::abort();
    return message;
  }
  void decode(const Bytes& jpeg, Bytes& picture) override {
    if (!decoder.decode(jpeg, picture)) std::abort();
  }
};

// What they did before.
struct OpenCv : Path {
  Bytes encode(const Bytes& rgb, int width, int height, int quality) override {
    cv::Mat in(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data())), bgr;
    cv::cvtColor(in, bgr, cv::COLOR_RGB2BGR);
    Bytes bytes;
    cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
    return bytes;
  }
  void decode(const Bytes& jpeg, Bytes& picture) override {
    const cv::Mat bgr = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    if (bgr.empty()) std::abort();
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    picture = Bytes(rgb.data, rgb.data + rgb.total() * 3);  // HeadsetView's per-frame vector
  }
};

struct Figures {
  std::vector<double> encode_ms, decode_ms;
  double bytes = 0, mad = 0;
  double encode_mallocs = 0, encode_kb = 0, decode_mallocs = 0, decode_kb = 0;  // per frame
};

template <class F>
double time_ms(F&& f) {
  const auto start = Clock::now();
  f();
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The heap's work for `f` over every picture, per picture.
template <class F>
void heap_work(std::size_t pictures, F&& f, double& mallocs, double& kb) {
  const long m0 = g_mallocs.load(), b0 = g_malloc_bytes.load();
  for (std::size_t i = 0; i < pictures; ++i) f(i);
  mallocs = static_cast<double>(g_mallocs.load() - m0) / static_cast<double>(pictures);
  kb = static_cast<double>(g_malloc_bytes.load() - b0) / 1024.0 / static_cast<double>(pictures);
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
  for (int i = 0; i < count; ++i) {
    renderer.render(head_pose(3.0, 9.5, 0.3, {0.05, 0, 1.3}, -1.0 + 2.0 * i / count, 0.1, 0.0),
                    left, right);
    frames.push_back(left.data);
  }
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
  mavi::cli::add_number(app, "--repeats", repeats, mavi::cli::Interval::closed(1, 1000), "repeats");
  mavi::cli::add_number(app, "--quality", quality, mavi::cli::Interval::closed(1, 100),
                        "JPEG quality (the camera driver's default is 80)");
  app.add_flag("--synthetic", synthetic,
               "mavi_jpeg's seeded test pictures instead of the simulator's rendering");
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
  const std::size_t m = frames.size();
  std::printf("picture=%s width=%d height=%d quality=%d frames=%d pictures=%d repeats=%d\n",
              synthetic ? "synthetic" : "rendered", width, height, quality, frames_n, pictures,
              repeats);

  Turbo turbo;
  OpenCv opencv;
  Path* paths[2] = {&turbo, &opencv};
  Figures figures[2];
  std::vector<Bytes> jpegs[2] = {std::vector<Bytes>(m), std::vector<Bytes>(m)};
  Bytes decoded[2];
  for (int r = -1; r < repeats; ++r) {  // r = -1: a warm-up, not counted
    for (int i = 0; i < frames_n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) % m;
      for (int j = 0; j < 2; ++j) {
        const int c = (i + j) % 2;  // who goes first alternates
        const double ms =
            time_ms([&] { jpegs[c][k] = paths[c]->encode(frames[k], width, height, quality); });
        if (r >= 0) figures[c].encode_ms.push_back(ms);
      }
      for (int j = 0; j < 2; ++j) {
        const int c = (i + j) % 2;
        const double ms = time_ms([&] { paths[c]->decode(jpegs[c][k], decoded[c]); });
        if (r >= 0) figures[c].decode_ms.push_back(ms);
      }
    }
  }
  for (int c = 0; c < 2; ++c) {
    Figures& f = figures[c];
    Bytes picture;
    heap_work(
        m,
        [&](std::size_t k) { jpegs[c][k] = paths[c]->encode(frames[k], width, height, quality); },
        f.encode_mallocs, f.encode_kb);
    paths[c]->decode(jpegs[c][0], picture);  // the kept buffer sized, as after the first frame
    heap_work(
        m, [&](std::size_t k) { paths[c]->decode(jpegs[c][k], picture); }, f.decode_mallocs,
        f.decode_kb);
    for (std::size_t k = 0; k < m; ++k) {
      paths[c]->decode(jpegs[c][k], picture);
      f.mad += codec::testing::mean_abs_diff(frames[k], picture) / static_cast<double>(m);
      f.bytes += static_cast<double>(jpegs[c][k].size()) / static_cast<double>(m);
    }
    std::printf(
        "codec=%s encode_ms=%.3f decode_ms=%.3f bytes_per_frame=%.0f mad=%.3f "
        "encode_mallocs_per_frame=%.1f encode_malloc_kb_per_frame=%.0f "
        "decode_mallocs_per_frame=%.1f decode_malloc_kb_per_frame=%.0f\n",
        c == 0 ? "turbojpeg" : "opencv", median(f.encode_ms), median(f.decode_ms), f.bytes, f.mad,
        f.encode_mallocs, f.encode_kb, f.decode_mallocs, f.decode_kb);
  }
  const double te = median(figures[0].encode_ms), td = median(figures[0].decode_ms);
  std::printf(
      "encode_speedup=%.2f decode_speedup=%.2f encode_target_ms=3 encode_within_target=%d\n",
      median(figures[1].encode_ms) / te, median(figures[1].decode_ms) / td, te <= 3.0 ? 1 : 0);

  // The steady state: one decoder, one kept buffer, every frame decoded into it.
  codec::JpegDecoder decoder;
  Bytes rgb;
  if (!decoder.decode(jpegs[0][0], rgb)) return 1;
  const std::uint8_t* storage = rgb.data();
  const std::size_t capacity = rgb.capacity();
  const long news = g_news.load();
  bool ok = true;
  for (int i = 0; i < frames_n; ++i)
    ok = ok && decoder.decode(jpegs[0][static_cast<std::size_t>(i) % m], rgb);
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
