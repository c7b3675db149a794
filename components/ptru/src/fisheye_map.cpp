#include "fisheye_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fixed_point_map.hpp"

namespace mavi::ptru::detail {
namespace {

// Fisheye (equidistant). The picture's pixel of a display pixel: the ray (x, y, z) = M · (ox, oy,
// 1), its angle θ = atan2(r, z) from the axis, r = |(x, y)|, and s = f · θ · (x, y) / r + c; no
// light beyond θ_max = (W_c / 2) / f_x. Computed exactly (double) only at the nodes of a grid of
// kStep display pixels, and bilinearly in between (along the node rows, then down the display
// rows). The map is smooth wherever θ stays clear of π (the ray straight backwards, where all
// directions around meet on the circle r = f π); its curvature comes mostly from the view's own
// pinhole projection, and with 8 pixels the interpolation is within 0.03 px of the exact map
// (0.01 px on average) for a 640 × 480 view of 92°, 0.08 px (0.02) for 400 × 400 of 92°, 0.19 px
// (0.03) for 640 × 480 of 137°, about OpenCV's own rounding to 1/32 px; every 16 pixels it was
// four times that. A pixel is covered when its interpolated s lies in the picture (half a pixel
// beyond its edge, sampled clamped to the edge as the reference does) and inside the lens's
// circle, |(s − c) / f| ≤ θ_max (for the exact map |(s − c) / f| = θ). A grid cell with a corner
// beyond kSmooth is not interpolated: black when all its corners are beyond θ_max, else computed
// pixel by pixel (only lenses wider than 2 kSmooth, 286°, have such cells with light in them).
constexpr int kStep = 8;
constexpr double kSmooth = 2.5;  // rad

struct Node {
  double su, sv, theta;
};

Node fisheye_node(const Intrinsics& cam, const Eigen::Matrix3d& m, const Intrinsics& view, double u,
                  double v) {
  const Eigen::Vector3d ray =
      m * Eigen::Vector3d((u - view.cx) / view.fx, (v - view.cy) / view.fy, 1);
  const double r = std::sqrt(ray[0] * ray[0] + ray[1] * ray[1]), theta = std::atan2(r, ray[2]);
  const double scale = r > 1e-12 ? theta / r : 1.0 / std::max(ray[2], 1e-12);
  return {cam.fx * ray[0] * scale + cam.cx, cam.fy * ray[1] * scale + cam.cy, theta};
}

// A picture position that is not in the picture: what a pixel without light is given.
constexpr float kNowhere = -100;

// A node row's picture coordinates at every display pixel of the row: linear between its nodes.
void upsample_row(const std::vector<Node>& nodes, int gx, int j, int width, float* su, float* sv) {
  for (int i = 0; i + 1 < gx; ++i) {
    const Node &a = nodes[static_cast<std::size_t>(j) * gx + i],
               &b = nodes[static_cast<std::size_t>(j) * gx + i + 1];
    const int u0 = i * kStep, u1 = std::min(u0 + kStep, width);
    for (int u = u0; u < u1; ++u) {
      const double t = static_cast<double>(u - u0) / kStep;
      su[u] = static_cast<float>(a.su + (b.su - a.su) * t);
      sv[u] = static_cast<float>(a.sv + (b.sv - a.sv) * t);
    }
  }
}

}  // namespace

std::size_t fisheye_map(const Intrinsics& cam, const Eigen::Matrix3d& m, const Intrinsics& view,
                        cv::Mat& map_xy, cv::Mat& map_frac) {
  const double theta_max = (cam.width / 2.0) / cam.fx;
  // In the picture, half a pixel beyond its edge pixels' centres, and within the lens's circle.
  const auto right = static_cast<float>(cam.width - 1), bottom = static_cast<float>(cam.height - 1);
  const RowCoverage lens{right,
                         bottom,
                         -0.5f,
                         right + 0.5f,
                         -0.5f,
                         bottom + 0.5f,
                         static_cast<float>(cam.cx),
                         static_cast<float>(cam.cy),
                         static_cast<float>(1 / cam.fx),
                         static_cast<float>(1 / cam.fy),
                         static_cast<float>(theta_max * theta_max)};
  // Nodes at multiples of kStep, the last beyond the last pixel; a cell's class from its corners.
  const int gx = (view.width - 1) / kStep + 2, gy = (view.height - 1) / kStep + 2;
  enum Cell : std::uint8_t { kInterpolated, kDark, kExact };
  thread_local std::vector<Node> nodes;
  thread_local std::vector<Cell> cells;
  thread_local std::vector<std::uint8_t> all_interpolated;  // per row of cells
  // The picture's coordinates along the node rows above and below a display row, and on it.
  thread_local std::vector<float> above_su, above_sv, below_su, below_sv, su, sv;
  nodes.resize(static_cast<std::size_t>(gx) * gy);
  cells.resize(static_cast<std::size_t>(gx - 1) * (gy - 1));
  all_interpolated.assign(static_cast<std::size_t>(gy - 1), 1);
  for (auto* row : {&above_su, &above_sv, &below_su, &below_sv, &su, &sv})
    row->resize(static_cast<std::size_t>(view.width));
  map_xy.create(view.height, view.width, CV_16SC2);
  map_frac.create(view.height, view.width, CV_16UC1);
  for (int j = 0; j < gy; ++j)
    for (int i = 0; i < gx; ++i)
      nodes[static_cast<std::size_t>(j) * gx + i] =
          fisheye_node(cam, m, view, i * kStep, j * kStep);
  for (int j = 0; j + 1 < gy; ++j) {
    for (int i = 0; i + 1 < gx; ++i) {
      double most = 0, least = M_PI;
      for (int c = 0; c < 4; ++c) {
        const double theta = nodes[static_cast<std::size_t>(j + c / 2) * gx + i + c % 2].theta;
        most = std::max(most, theta);
        least = std::min(least, theta);
      }
      const Cell cell = most <= kSmooth ? kInterpolated : least > theta_max ? kDark : kExact;
      cells[static_cast<std::size_t>(j) * (gx - 1) + i] = cell;
      if (cell != kInterpolated) all_interpolated[static_cast<std::size_t>(j)] = 0;
    }
  }
  std::size_t covered = 0;
  int upsampled = -2;  // the node row now in `above` (none: not one before the first)
  for (int v = 0; v < view.height; ++v) {
    const int j = v / kStep;
    if (upsampled != j) {
      if (upsampled == j - 1) {
        std::swap(above_su, below_su);
        std::swap(above_sv, below_sv);
      } else {
        upsample_row(nodes, gx, j, view.width, above_su.data(), above_sv.data());
      }
      upsample_row(nodes, gx, j + 1, view.width, below_su.data(), below_sv.data());
      upsampled = j;
    }
    const auto t = static_cast<float>(v - j * kStep) / kStep;
    short* xy = map_xy.ptr<short>(v);
    unsigned short* frac = map_frac.ptr<unsigned short>(v);
    if (all_interpolated[static_cast<std::size_t>(j)]) {
      covered += static_cast<std::size_t>(write_map_row(lens, above_su.data(), below_su.data(),
                                                        above_sv.data(), below_sv.data(), t, 0,
                                                        view.width - 1, view.width, xy, frac));
      continue;
    }
    for (int u = 0; u < view.width; ++u) {
      const auto k = static_cast<std::size_t>(u);
      su[k] = above_su[k] + (below_su[k] - above_su[k]) * t;
      sv[k] = above_sv[k] + (below_sv[k] - above_sv[k]) * t;
    }
    for (int i = 0; i + 1 < gx; ++i) {
      const Cell cell = cells[static_cast<std::size_t>(j) * (gx - 1) + i];
      const int u0 = i * kStep, u1 = std::min(u0 + kStep, view.width);
      for (int u = u0; cell != kInterpolated && u < u1; ++u) {
        const auto k = static_cast<std::size_t>(u);
        if (cell == kDark) {
          su[k] = kNowhere;
          continue;
        }
        const Node e = fisheye_node(cam, m, view, u, v);
        su[k] = e.theta <= theta_max ? static_cast<float>(e.su) : kNowhere;
        sv[k] = static_cast<float>(e.sv);
      }
    }
    covered +=
        static_cast<std::size_t>(write_map_row(lens, su.data(), su.data(), sv.data(), sv.data(), 0,
                                               0, view.width - 1, view.width, xy, frac));
  }
  return covered;
}

}  // namespace mavi::ptru::detail
