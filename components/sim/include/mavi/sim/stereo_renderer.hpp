#pragma once
// The head's stereo pair, rendered from the simulated world: walls (and furniture) extruded from
// the map to `wall_height`, a floor and a ceiling, each textured so that stereo matching has
// something to match — a texture is a function of the world point, never of the pixel, so the
// left and right views agree on it and disparity is real.
//
// Rendering, exactly per pixel and cheap: every pixel's ray meets a wall or an obstacle's side or
// top, the floor or the ceiling. What a ray can meet depends only on its horizontal direction, so
// the azimuth is divided into `azimuth_bins` bins, and each bin's 2-D ray is walked from the camera
// through the map (occupancy_map.hpp), noting the obstacles it passes — where it enters and leaves
// them, their height and colour (world_regions.hpp) — up to the first full-height wall; once per
// frame, for the bins some pixel looks at, jumping over free space (src/azimuth_surfaces.hpp).
// Each pixel then looks its azimuth up and follows its own height along it: below an obstacle's
// top at its entry, it sees the side; above it, and below it at the exit, the top; above
// throughout, the next one; what is left is floor or ceiling. A row at a time, the two views
// together, in SSE2 or, where the CPU has them, AVX2 or AVX-512 (src/stereo_rows.hpp). Cameras:
// pinhole (fx = fy, principal point at the centre) or fisheye (equidistant, r = f·θ), per
// CameraModel. A 640 × 480 pair takes about 3 ms on one core (tests/bench/bench_render_main.cpp).
//
// Frames (REP 103/105): the head frame is x forward, y left, z up; a camera's optical frame is
// z forward, x right, y down. The left camera sits at +baseline/2 along the head's y axis.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/world_regions.hpp"

namespace mavi::sim {

struct CameraModel {
  enum class Kind { kPinhole, kFisheye };
  Kind kind = Kind::kPinhole;
  int width = 640, height = 480;
  double horizontal_fov = 1.2;  // rad: pinhole 69° (fx ≈ 467 px); fisheye up to π and beyond
  double focal_px() const;      // fx = fy
};

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> data;  // rgb8, row-major
};

// A rigid transform of the world (map) frame: rotation (row-major 3 × 3) and translation.
struct Transform3 {
  std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> t{0, 0, 0};
};

// The head in the map: the base's pose, the head's mounting point, then pan (z), tilt (y) and roll
// (x) in that order, as the PTRU stacks them.
Transform3 head_pose(double x, double y, double yaw, std::array<double, 3> head_offset, double pan,
                     double tilt, double roll);

struct SceneOptions {
  double wall_height = 2.5;  // m
  int azimuth_bins = 8192;   // a multiple of 4: each quadrant of azimuth has as many
  double max_range = 30.0;   // m
};

class StereoRenderer {
 public:
  StereoRenderer(const OccupancyMap& map, SceneOptions scene, CameraModel camera, double baseline_m,
                 std::vector<WorldRegion> regions = {});
  ~StereoRenderer();
  StereoRenderer(StereoRenderer&&) noexcept;
  StereoRenderer& operator=(StereoRenderer&&) noexcept;
  // Renders both views from the head's pose; the images are resized as needed. One thread.
  void render(const Transform3& head, RgbImage& left, RgbImage& right);
  const CameraModel& camera() const { return camera_; }
  double baseline() const { return baseline_; }

 private:
  struct Impl;  // the lens, the azimuth bins and the row buffers (src/stereo_renderer.cpp)
  CameraModel camera_;
  double baseline_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mavi::sim
