#include "pinhole_map.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "fixed_point_map.hpp"

namespace mavi::ptru::detail {
namespace {

// The picture positions of a row's n pixels, p = a + u · b (homogeneous) for u = 0 … n − 1,
// divided out exactly, in float (one vector division per eight pixels, so no grid to interpolate
// on): float's relative 6e-8 puts a position within a few 1e-4 px of the double-precision one
// for pictures of a few thousand pixels, far below remap's 1/32 px. Where the depth is 0 the
// position is not a number; such a pixel is never covered (write_map_row masks it).
MAVI_PTRU_AVX2_AND_BASELINE
void pinhole_row(const float* __restrict a, const float* __restrict b, int n, float* __restrict su,
                 float* __restrict sv) {
  const float ax = a[0], ay = a[1], az = a[2], bx = b[0], by = b[1], bz = b[2];
  for (int u = 0; u < n; ++u) {
    const auto fu = static_cast<float>(u);
    const float w = 1.0f / (az + bz * fu);
    su[u] = (ax + bx * fu) * w;
    sv[u] = (ay + by * fu) * w;
  }
}

// 16 rows of a 640 px box are 60 KB of map: they stay in a core's cache until they are used.
constexpr int kStripRows = 16;

}  // namespace

// A pixel is covered when its ray's depth z > 0 and −½ ≤ s_u ≤ W_c − ½, −½ ≤ s_v ≤ H_c − ½; with
// z > 0 each of these is a half-plane a · (u, v, 1) ≥ 0 in the display (s_u ≥ −½ ⇔ (h₀ + ½ h₂) ·
// p ≥ 0, ...), so the covered pixels of a row form one interval, found exactly from the five
// half-planes, and only the intervals' bounding box is mapped. Inside it the intervals, not the
// float positions, decide what is covered: the count is exact, and a position a rounding beyond
// the picture's half pixel is clamped to its edge, as the reference's taps are.
PinholeMap pinhole_map(const Intrinsics& cam, const Eigen::Matrix3d& h, const Intrinsics& view,
                       cv::Mat& map_xy, cv::Mat& map_frac,
                       const std::function<void(const cv::Rect&, int, int)>& strip_made) {
  Eigen::RowVector3d planes[5] = {
      h.row(2), h.row(0) + 0.5 * h.row(2), (cam.width - 0.5) * h.row(2) - h.row(0),
      h.row(1) + 0.5 * h.row(2), (cam.height - 0.5) * h.row(2) - h.row(1)};
  planes[0][2] -= 1e-9;  // z > 1e-9: nothing at the horizon of the picture's plane
  thread_local std::vector<std::pair<int, int>> spans;  // per row, [first, last] covered pixel
  spans.resize(static_cast<std::size_t>(view.height));
  PinholeMap result;
  int top = view.height, bottom = -1, left = view.width, right = -1;
  for (int v = 0; v < view.height; ++v) {
    double lo = 0, hi = view.width - 1;
    for (const Eigen::RowVector3d& a : planes) {
      const double c = a[1] * v + a[2];
      if (a[0] > 0) {
        lo = std::max(lo, -c / a[0]);
      } else if (a[0] < 0) {
        hi = std::min(hi, -c / a[0]);
      } else if (c < 0) {
        hi = -1;
      }
    }
    auto& span = spans[static_cast<std::size_t>(v)];
    span = {0, -1};
    if (lo <= hi) {
      span = {static_cast<int>(std::ceil(lo)), static_cast<int>(std::floor(hi))};
      if (span.second >= span.first) {
        result.covered += static_cast<std::size_t>(span.second - span.first + 1);
        top = std::min(top, v);
        bottom = v;
        left = std::min(left, span.first);
        right = std::max(right, span.second);
      }
    }
  }
  if (bottom < 0) return result;
  result.box = cv::Rect(left, top, right - left + 1, bottom - top + 1);
  const int n = result.box.width;
  map_xy.create(result.box.height, n, CV_16SC2);
  map_frac.create(result.box.height, n, CV_16UC1);
  const auto last_u = static_cast<float>(cam.width - 1),
             last_v = static_cast<float>(cam.height - 1);
  const RowCoverage in_span{last_u, last_v, -kUnbounded, kUnbounded, -kUnbounded, kUnbounded,
                            0,      0,      0,           0,          kUnbounded};
  thread_local std::vector<float> su, sv;
  su.resize(static_cast<std::size_t>(n));
  sv.resize(static_cast<std::size_t>(n));
  const Eigen::Vector3d step = h.col(0);
  const float b[3] = {static_cast<float>(step[0]), static_cast<float>(step[1]),
                      static_cast<float>(step[2])};
  for (int y = 0; y < result.box.height; ++y) {
    const int v = top + y;
    // The row's first pixel of the box; rounding it to float first keeps p = a + u · b exact to
    // float's precision of a and b alone.
    const Eigen::Vector3d start = h * Eigen::Vector3d(left, v, 1);
    const float a[3] = {static_cast<float>(start[0]), static_cast<float>(start[1]),
                        static_cast<float>(start[2])};
    pinhole_row(a, b, n, su.data(), sv.data());
    const auto [first, last] = spans[static_cast<std::size_t>(v)];
    write_map_row(in_span, su.data(), su.data(), sv.data(), sv.data(), 0, first - left, last - left,
                  n, map_xy.ptr<short>(y), map_frac.ptr<unsigned short>(y));
    if (strip_made && ((y + 1) % kStripRows == 0 || y + 1 == result.box.height))
      strip_made(result.box, y / kStripRows * kStripRows, y + 1);
  }
  return result;
}

}  // namespace mavi::ptru::detail
