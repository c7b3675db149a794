#include "mavi/sim/stereo_renderer.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "azimuth_surfaces.hpp"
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
        surfaces(map, std::move(regions), scene.wall_height, scene.azimuth_bins, scene.max_range),
        row(camera.width) {}
  void render_view(const Transform3& head, double y_offset, const CameraModel& camera,
                   RgbImage& out);

  SceneOptions scene;
  render::AzimuthSurfaces surfaces;
  render::RowBuffers row;
  // Fisheye: each pixel's w (stereo_rows.hpp), rows of row.padded_width, NaN outside the image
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
  if (scene.azimuth_bins < 1) fail("azimuth_bins must be at least 1");
  if (!(scene.wall_height > 0) || !(scene.max_range > 0)) {
    fail("wall_height and max_range must be positive");
  }
  impl_ = std::make_unique<Impl>(map, scene, camera, std::move(regions));
  if (camera.kind == CameraModel::Kind::kFisheye) {
    // Equidistant: the distance from the centre is the angle from the axis, θ = |(x, y)|, and
    // w = θ/tan θ (stereo_rows.hpp). Outside the image circle (the corners of a wide lens) there
    // is no light: NaN, drawn black.
    const int stride = impl_->row.padded_width;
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
  impl_->surfaces.update_map();  // one copy of the map for both views
  impl_->render_view(head, +baseline_ / 2, camera_, left);
  impl_->render_view(head, -baseline_ / 2, camera_, right);
}

void StereoRenderer::Impl::render_view(const Transform3& head, double y_offset,
                                       const CameraModel& camera, RgbImage& out) {
  out.width = camera.width;
  out.height = camera.height;
  out.data.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const auto& R = head.r;
  // The camera centre: the head point moved along the head's y axis.
  const double px = head.t[0] + R[1] * y_offset, py = head.t[1] + R[4] * y_offset,
               pz = head.t[2] + R[7] * y_offset;
  surfaces.begin(px, py, pz);
  render::ViewFrame view;
  view.x = static_cast<float>(px);
  view.y = static_cast<float>(py);
  view.z = static_cast<float>(pz);
  view.ceiling = static_cast<float>(scene.wall_height);
  for (int k = 0; k < 3; ++k) {
    view.r0[k] = static_cast<float>(R[3 * k]);
    view.r1[k] = static_cast<float>(R[3 * k + 1]);
    view.r2[k] = static_cast<float>(R[3 * k + 2]);
  }
  view.focal = static_cast<float>(camera.focal_px());
  view.cx = static_cast<float>(camera.width / 2.0 - 0.5);
  view.cy = static_cast<float>(camera.height / 2.0 - 0.5);
  view.bins = scene.azimuth_bins;
  view.empty_bin = surfaces.empty_bin();
  const auto stride = static_cast<std::size_t>(row.padded_width);
  for (int v = 0; v < camera.height; ++v) {
    render::trace_row(view, v, w.empty() ? nullptr : w.data() + v * stride, row);
    render::find_obstacles(view, camera.width, surfaces, row);
    render::shade_row(row, camera.width, out.data.data() + static_cast<std::size_t>(v) * out.width * 3);
  }
}

}  // namespace mavi::sim
