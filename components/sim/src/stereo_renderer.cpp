#include "mavi/sim/stereo_renderer.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "azimuth_surfaces.hpp"
#include "obstacle_grid.hpp"
#include "stereo_rows.hpp"

namespace mavi::sim {

double CameraModel::focal_px() const {
  // Pinhole: the half-width covers half the field of view, tan. Fisheye (equidistant): angle.
  return kind == Kind::kPinhole ? (width / 2.0) / std::tan(horizontal_fov / 2)
                                : (width / 2.0) / (horizontal_fov / 2);
}

Transform3 head_pose(double x, double y, double yaw, std::array<double, 3> offset, double pan,
                     double tilt, double roll) {
  // R = Rz(yaw + pan) · Ry(tilt) · Rx(roll); the head point is the base pose plus the offset.
  const double a = yaw + pan, cz = std::cos(a), sz = std::sin(a);
  const double cy = std::cos(tilt), sy = std::sin(tilt), cx = std::cos(roll), sx = std::sin(roll);
  Transform3 t;
  t.r = {cz * cy,
         cz * sy * sx - sz * cx,
         cz * sy * cx + sz * sx,  //
         sz * cy,
         sz * sy * sx + cz * cx,
         sz * sy * cx - cz * sx,  //
         -sy,
         cy * sx,
         cy * cx};
  const double c = std::cos(yaw), s = std::sin(yaw);
  t.t = {x + c * offset[0] - s * offset[1], y + s * offset[0] + c * offset[1], offset[2]};
  return t;
}

struct StereoRenderer::Impl {
  Impl(const OccupancyMap& map, const SceneOptions& scene, const CameraModel& camera,
       std::vector<WorldRegion> regions)
      : scene(scene),
        grid(map, std::move(regions), scene.wall_height),
        views{render::AzimuthSurfaces(grid, scene.azimuth_bins, scene.max_range),
              render::AzimuthSurfaces(grid, scene.azimuth_bins, scene.max_range)},
        rays(camera.width),
        shades(camera.width) {}

  SceneOptions scene;
  render::ObstacleGrid grid;                     // the map's copy, for both views
  std::array<render::AzimuthSurfaces, 2> views;  // left, right
  render::RowRays rays;                          // one row's rays, the same for both views
  render::RowShades shades;
  // Fisheye: each pixel's w (stereo_rows.hpp), rows of padded(width), NaN outside the image
  // circle. Empty for a pinhole (w = 1).
  std::vector<float> w;
};

StereoRenderer::StereoRenderer(const OccupancyMap& map, SceneOptions scene, CameraModel camera,
                               double baseline_m, std::vector<WorldRegion> regions)
    : camera_(camera), baseline_(baseline_m) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("StereoRenderer: " + what);
  };
  if (camera.width < 1 || camera.height < 1) fail("the camera's image is empty");
  if (!(camera.horizontal_fov > 0)) fail("horizontal_fov must be positive");
  if (camera.kind == CameraModel::Kind::kPinhole && !(camera.horizontal_fov < M_PI)) {
    fail("a pinhole camera sees less than 180 degrees");
  }
  if (!(camera.horizontal_fov < 2 * M_PI)) fail("a camera sees less than 360 degrees");
  if (scene.azimuth_bins < 4 || scene.azimuth_bins % 4 != 0) {
    fail("azimuth_bins must be a positive multiple of 4 (a whole number per quadrant)");
  }
  if (!(scene.wall_height > 0) || !(scene.max_range > 0)) {
    fail("wall_height and max_range must be positive");
  }
  impl_ = std::make_unique<Impl>(map, scene, camera, std::move(regions));
  if (camera.kind == CameraModel::Kind::kFisheye) {
    // Equidistant: the distance from the centre is the angle from the axis, θ = |(x, y)|, and
    // w = θ/tan θ (stereo_rows.hpp). Outside the image circle (the corners of a wide lens) there
    // is no light: NaN, drawn black.
    const int stride = render::padded(camera.width);
    const double f = camera.focal_px(), cx = camera.width / 2.0 - 0.5,
                 cy = camera.height / 2.0 - 0.5;
    impl_->w.resize(static_cast<std::size_t>(stride) * camera.height);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < stride; ++u) {
        const double theta = std::hypot((u - cx) / f, (v - cy) / f);
        impl_->w[static_cast<std::size_t>(v) * stride + u] =
            u >= camera.width || theta > camera.horizontal_fov / 2
                ? std::numeric_limits<float>::quiet_NaN()
                : static_cast<float>(theta < 1e-12 ? 1.0 : theta / std::tan(theta));
      }
    }
  }
}

StereoRenderer::~StereoRenderer() = default;
StereoRenderer::StereoRenderer(StereoRenderer&&) noexcept = default;
StereoRenderer& StereoRenderer::operator=(StereoRenderer&&) noexcept = default;

void StereoRenderer::render(const Transform3& head, RgbImage& left, RgbImage& right) {
  Impl& m = *impl_;
  m.grid.update();  // one copy of the map for both views
  const auto& R = head.r;
  render::HeadFrame frame;
  for (int k = 0; k < 3; ++k) {
    frame.r0[k] = static_cast<float>(R[3 * k]);
    frame.r1[k] = static_cast<float>(R[3 * k + 1]);
    frame.r2[k] = static_cast<float>(R[3 * k + 2]);
  }
  frame.focal = static_cast<float>(camera_.focal_px());
  frame.cx = static_cast<float>(camera_.width / 2.0 - 0.5);
  frame.cy = static_cast<float>(camera_.height / 2.0 - 0.5);
  frame.bins = m.scene.azimuth_bins;
  frame.empty_bin = m.views[0].empty_bin();
  // The camera centres: the head point moved ±baseline/2 along the head's y axis (left +).
  std::array<render::EyeFrame, 2> eyes;
  std::array<RgbImage*, 2> images{&left, &right};
  for (int e = 0; e < 2; ++e) {
    const double offset = e == 0 ? baseline_ / 2 : -baseline_ / 2;
    const double x = head.t[0] + R[1] * offset, y = head.t[1] + R[4] * offset,
                 z = head.t[2] + R[7] * offset;
    m.views[e].begin(x, y);
    eyes[e] = {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z),
               static_cast<float>(m.scene.wall_height)};
    images[e]->width = camera_.width;
    images[e]->height = camera_.height;
    images[e]->data.resize(static_cast<std::size_t>(camera_.width) * camera_.height * 3);
  }
  const render::RowPasses& passes = render::RowPasses::best();
  const auto stride = static_cast<std::size_t>(render::padded(camera_.width));
  const auto row_bytes = static_cast<std::size_t>(camera_.width) * 3;
  for (int v = 0; v < camera_.height; ++v) {
    passes.trace_rays(frame, v, m.w.empty() ? nullptr : m.w.data() + v * stride, m.rays);
    for (int e = 0; e < 2; ++e) {
      passes.find_floor(eyes[e], frame.empty_bin, m.rays, m.shades);
      render::find_obstacles(eyes[e], camera_.width, m.rays, m.views[e], m.shades);
      passes.shade_row(m.shades, camera_.width, images[e]->data.data() + v * row_bytes);
    }
  }
}

}  // namespace mavi::sim
