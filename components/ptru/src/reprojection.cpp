#include "mavi/ptru/reprojection.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fisheye_map.hpp"

namespace mavi::ptru {

Intrinsics Intrinsics::pinhole(int width, int height, double fov) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = (width / 2.0) / std::tan(fov / 2);
  k.cx = width / 2.0 - 0.5;
  k.cy = height / 2.0 - 0.5;
  return k;
}

namespace {

// The optical frame (x right, y down, z forward) in the head frame (x forward, y left, z up):
// Rz(−π/2) · Rx(−π/2), the URDF's rpy (−π/2, 0, −π/2); it takes optical coordinates to the head's,
// o ↦ (o_z, −o_x, −o_y).
Eigen::Quaterniond optical_in_head() { return about_z(-M_PI / 2) * about_x(-M_PI / 2); }

void check(const std::vector<std::uint8_t>& source, const Intrinsics& cam, const Intrinsics& view) {
  // 16-bit map coordinates (and a sane bound on memory) limit the sizes.
  const auto valid = [](const Intrinsics& k) {
    return k.width > 0 && k.height > 0 && k.width <= 16384 && k.height <= 16384 &&
           std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0 && k.fy > 0 &&
           std::isfinite(k.cx) && std::isfinite(k.cy);
  };
  if (!valid(cam))
    throw std::invalid_argument("reproject: the camera's intrinsics are not a camera's");
  if (!valid(view))
    throw std::invalid_argument("reproject: the view's intrinsics are not a camera's");
  const std::size_t expected = static_cast<std::size_t>(cam.width) * cam.height * 3;
  if (source.size() != expected)
    throw std::invalid_argument("reproject: the picture has " + std::to_string(source.size()) +
                                " bytes, not the camera's " + std::to_string(cam.width) + " × " +
                                std::to_string(cam.height) + " × 3");
}

// The rotation from the display's optical frame into the capture camera's, as a matrix M: a
// display ray (ox, oy, 1) is M · (ox, oy, 1) in the capture camera's optical frame.
Eigen::Matrix3d turn_matrix(const Eigen::Quaterniond& capture, const Eigen::Quaterniond& display) {
  const Eigen::Quaterniond turn = view_rotation(capture, display);
  if (!turn.coeffs().allFinite())
    throw std::invalid_argument("reproject: an orientation is not a rotation");
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    Vec3 e{0, 0, 0};
    e[static_cast<std::size_t>(i)] = 1;
    const Vec3 c = rotate(turn, e);
    m.col(i) << c[0], c[1], c[2];
  }
  return m;
}

// Pinhole. The homography H = K_c · M · K_d⁻¹ takes a display pixel (u, v, 1) to the picture's,
// homogeneous; both K put pixel centres at integers, as OpenCV does, so H is used as it is
// (WARP_INVERSE_MAP: H maps the output to the input). H's third row is the ray's z (K_c's third
// row is (0, 0, 1)). A pixel is covered when z > 0 and −½ ≤ s_u ≤ W_c − ½, −½ ≤ s_v ≤ H_c − ½,
// and with z > 0 each of these is a half-plane a · (u, v, 1) ≥ 0 in the display (s_u ≥ −½ ⇔
// (h₀ + ½ h₂) · p ≥ 0, ...): the covered pixels of a row form one interval, found exactly from the
// five half-planes. The warp replicates the picture's edge (the half pixel beyond it samples the
// edge, as the reference does) and everything outside the intervals is set black.
double reproject_pinhole(const cv::Mat& src, const Intrinsics& cam, const Eigen::Matrix3d& m,
                         const Intrinsics& view, cv::Mat& dst) {
  Eigen::Matrix3d kc, kd_inv;
  kc << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
  kd_inv << 1 / view.fx, 0, -view.cx / view.fx, 0, 1 / view.fy, -view.cy / view.fy, 0, 0, 1;
  const Eigen::Matrix3d h = kc * m * kd_inv;
  Eigen::RowVector3d planes[5] = {
      h.row(2), h.row(0) + 0.5 * h.row(2), (cam.width - 0.5) * h.row(2) - h.row(0),
      h.row(1) + 0.5 * h.row(2), (cam.height - 0.5) * h.row(2) - h.row(1)};
  planes[0][2] -= 1e-9;  // z > 1e-9: nothing at the horizon of the picture's plane
  thread_local std::vector<std::pair<int, int>> spans;  // per row, [first, last] covered pixel
  spans.resize(static_cast<std::size_t>(view.height));
  std::size_t covered = 0;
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
        covered += static_cast<std::size_t>(span.second - span.first + 1);
        top = std::min(top, v);
        bottom = v;
        left = std::min(left, span.first);
        right = std::max(right, span.second);
      }
    }
  }
  if (bottom >= 0) {
    // Only the covered pixels' bounding box is warped: a display pixel (x, y) of the box is
    // (x + left, y + top) of the view.
    cv::Mat box = dst(cv::Rect(left, top, right - left + 1, bottom - top + 1));
    Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
    shift(0, 2) = left;
    shift(1, 2) = top;
    const Eigen::Matrix3d hb = h * shift;
    cv::Matx33d hcv;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) hcv(r, c) = hb(r, c);
    const std::uint8_t* before = box.data;
    cv::warpPerspective(src, box, hcv, box.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                        cv::BORDER_REPLICATE);
    if (box.data != before) throw std::logic_error("reproject: the warp left the output's memory");
  }
  const std::size_t row = static_cast<std::size_t>(view.width) * 3;
  for (int v = 0; v < view.height; ++v) {
    std::uint8_t* p = dst.ptr<std::uint8_t>(v);
    const auto [first, last] = spans[static_cast<std::size_t>(v)];
    if (last < first) {
      std::fill(p, p + row, 0);
    } else {
      std::fill(p, p + static_cast<std::size_t>(first) * 3, 0);
      std::fill(p + static_cast<std::size_t>(last + 1) * 3, p + row, 0);
    }
  }
  return 1.0 - static_cast<double>(covered) / (static_cast<double>(view.width) * view.height);
}

// The last map made on this thread and what it was made for. mavi::HeadsetView re-projects both
// eyes of a pair through one lens model for one turn: the second eye's map is the first's.
struct FisheyeMap {
  bool valid = false;
  Intrinsics cam, view;
  Eigen::Matrix3d m;
  std::size_t covered = 0;
  cv::Mat xy, frac;
};

double reproject_fisheye(const cv::Mat& src, const Intrinsics& cam, const Eigen::Matrix3d& m,
                         const Intrinsics& view, cv::Mat& dst) {
  thread_local FisheyeMap map;
  if (!(map.valid && map.cam == cam && map.view == view && map.m == m)) {
    map.valid = false;  // until it is whole
    map.covered = detail::fisheye_map(cam, m, view, map.xy, map.frac);
    map.cam = cam;
    map.view = view;
    map.m = m;
    map.valid = true;
  }
  const std::uint8_t* before = dst.data;
  cv::remap(src, dst, map.xy, map.frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar());
  if (dst.data != before) throw std::logic_error("reproject: the remap left the output's memory");
  return 1.0 - static_cast<double>(map.covered) / (static_cast<double>(view.width) * view.height);
}

}  // namespace

Eigen::Quaterniond view_rotation(const Eigen::Quaterniond& capture,
                                 const Eigen::Quaterniond& display) {
  // From the display head's frame into the capture head's, conjugated into optical axes.
  const Eigen::Quaterniond rel = canonical(capture.conjugate() * display);
  return canonical(optical_in_head().conjugate() * rel * optical_in_head());
}

double reproject(const std::vector<std::uint8_t>& source, const Intrinsics& cam,
                 const Eigen::Quaterniond& capture, const Eigen::Quaterniond& display,
                 const Intrinsics& view, std::vector<std::uint8_t>& out) {
  check(source, cam, view);
  const Eigen::Matrix3d m = turn_matrix(capture, display);
  // Every byte of `out` is written below: resizing keeps its storage when the size is right.
  out.resize(static_cast<std::size_t>(view.width) * view.height * 3);
  // OpenCV only reads the source (the const_cast is for its Mat header).
  const cv::Mat src(cam.height, cam.width, CV_8UC3, const_cast<std::uint8_t*>(source.data()));
  cv::Mat dst(view.height, view.width, CV_8UC3, out.data());
  return cam.fisheye ? reproject_fisheye(src, cam, m, view, dst)
                     : reproject_pinhole(src, cam, m, view, dst);
}

}  // namespace mavi::ptru
