#include "mavi/ptru/reprojection.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fisheye_map.hpp"
#include "pinhole_map.hpp"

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

bool Intrinsics::valid() const {
  // 16-bit map coordinates (and a sane bound on memory) limit the sizes.
  return width > 0 && height > 0 && width <= 16384 && height <= 16384 && std::isfinite(fx) &&
         std::isfinite(fy) && fx > 0 && fy > 0 && std::isfinite(cx) && std::isfinite(cy);
}

namespace {

// The optical frame (x right, y down, z forward) in the head frame (x forward, y left, z up):
// Rz(−π/2) · Rx(−π/2), the URDF's rpy (−π/2, 0, −π/2); it takes optical coordinates to the head's,
// o ↦ (o_z, −o_x, −o_y).
Eigen::Quaterniond optical_in_head() { return about_z(-M_PI / 2) * about_x(-M_PI / 2); }

void check(const std::vector<std::uint8_t>& source, const Intrinsics& cam, const Intrinsics& view) {
  if (!cam.valid())
    throw std::invalid_argument("reproject: the camera's intrinsics are not a camera's");
  if (!view.valid())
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

// The last map made on this thread for a lens model and what it was made for. mavi::HeadsetView
// re-projects both eyes of a pair through one lens model for one turn: the second eye's map is
// the first's.
struct CachedMap {
  bool valid = false;
  Intrinsics cam, view;
  Eigen::Matrix3d m;
  std::size_t covered = 0;
  cv::Rect box;  // where the map is in the view (all of it for the fisheye's)
  cv::Mat xy, frac;
};

// Blacks out the view outside `box`, where no map is: each byte of `dst` is written once.
void blacken_outside(const cv::Rect& box, cv::Mat& dst) {
  const std::size_t row = static_cast<std::size_t>(dst.cols) * 3;
  for (int v = 0; v < dst.rows; ++v) {
    std::uint8_t* p = dst.ptr<std::uint8_t>(v);
    if (v < box.y || v >= box.y + box.height) {
      std::fill(p, p + row, 0);
    } else {
      std::fill(p, p + static_cast<std::size_t>(box.x) * 3, 0);
      std::fill(p + static_cast<std::size_t>(box.x + box.width) * 3, p + row, 0);
    }
  }
}

// Remaps rows [first, end) of the map's box into the view.
void remap_rows(const cv::Mat& src, const CachedMap& map, int first, int end, cv::Mat& dst) {
  const cv::Rect rows(0, first, map.box.width, end - first);
  cv::Mat part = dst(rows + map.box.tl());
  const std::uint8_t* before = part.data;
  cv::remap(src, part, map.xy(rows), map.frac(rows), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar());
  if (part.data != before) throw std::logic_error("reproject: the remap left the output's memory");
}

double uncovered_share(const CachedMap& map, const cv::Mat& dst) {
  return 1.0 - static_cast<double>(map.covered) / (static_cast<double>(dst.cols) * dst.rows);
}

// Pinhole. The homography H = K_c · M · K_d⁻¹ takes a display pixel (u, v, 1) to the picture's,
// homogeneous; both K put pixel centres at integers, as OpenCV does. H's third row is the ray's z
// (K_c's third row is (0, 0, 1)). The map covers the covered pixels' bounding box (pinhole_map).
double reproject_pinhole(const cv::Mat& src, const Intrinsics& cam, const Eigen::Matrix3d& m,
                         const Intrinsics& view, cv::Mat& dst) {
  thread_local CachedMap map;
  if (!(map.valid && map.cam == cam && map.view == view && map.m == m)) {
    map.valid = false;  // until it is whole
    Eigen::Matrix3d kc, kd_inv;
    kc << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
    kd_inv << 1 / view.fx, 0, -view.cx / view.fx, 0, 1 / view.fy, -view.cy / view.fy, 0, 0, 1;
    // Each strip of the map is remapped as soon as it is made, from the cache: remapping the
    // whole map after making it cost 0.2-0.7 ms more per eye (mavi_bench_reprojection).
    const detail::PinholeMap made = detail::pinhole_map(
        cam, kc * m * kd_inv, view, map.xy, map.frac, [&](const cv::Rect& box, int first, int end) {
          map.box = box;
          remap_rows(src, map, first, end, dst);
        });
    map.covered = made.covered;
    map.box = made.box;
    map.cam = cam;
    map.view = view;
    map.m = m;
    map.valid = true;
  } else if (!map.box.empty()) {
    remap_rows(src, map, 0, map.box.height, dst);
  }
  blacken_outside(map.box, dst);
  return uncovered_share(map, dst);
}

double reproject_fisheye(const cv::Mat& src, const Intrinsics& cam, const Eigen::Matrix3d& m,
                         const Intrinsics& view, cv::Mat& dst) {
  thread_local CachedMap map;
  if (!(map.valid && map.cam == cam && map.view == view && map.m == m)) {
    map.valid = false;  // until it is whole
    map.covered = detail::fisheye_map(cam, m, view, map.xy, map.frac);
    map.box = cv::Rect(0, 0, view.width, view.height);
    map.cam = cam;
    map.view = view;
    map.m = m;
    map.valid = true;
  }
  remap_rows(src, map, 0, map.box.height, dst);
  return uncovered_share(map, dst);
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
