#pragma once
// The stereo renderer as it was before it was made fast (git history: stereo_renderer.cpp before
// the "render fast" change), kept verbatim as the test's reference: every pixel of every frame
// computed in double precision, one pixel at a time. stereo_renderer_test.cpp compares the fast
// renderer against it; nothing else uses it.
//
// What it draws (the model the fast renderer must reproduce): each frame first walks
// `azimuth_bins` 2-D rays, uniform in "diamond angle", from the camera through the map, noting
// the obstacles each passes (entry and exit distance, height, colour, where along the face it
// enters) up to the first full-height wall. Each pixel then looks its azimuth bin up and follows
// its own height along it: side, top, the next obstacle, or else floor or ceiling.
#include <array>
#include <cstdint>
#include <vector>

#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/stereo_renderer.hpp"
#include "mavi/sim/world_regions.hpp"

namespace mavi::sim::testing {

class ReferenceStereoRenderer {
 public:
  ReferenceStereoRenderer(const OccupancyMap& map, SceneOptions scene, CameraModel camera,
                          double baseline_m, std::vector<WorldRegion> regions = {});
  void render(const Transform3& head, RgbImage& left, RgbImage& right);

 private:
  void render_one(const Transform3& head, double y_offset, RgbImage& out);

  const OccupancyMap& map_;
  SceneOptions scene_;
  CameraModel camera_;
  double baseline_;
  std::vector<std::array<float, 3>> rays_;  // per pixel, in the optical frame, unit length
  struct Surface {
    float d_in = 0, d_out = 0;
    float s = 0;
    float height = 0;
    std::array<int, 3> colour{};
  };
  static constexpr int kSurfaces = 4;
  void walk(double x, double y, double angle, std::array<Surface, kSurfaces>& out,
            std::uint8_t& count) const;
  std::vector<WorldRegion> regions_;
  std::vector<std::array<Surface, kSurfaces>> surfaces_;
  std::vector<std::uint8_t> surface_count_;
};

}  // namespace mavi::sim::testing
