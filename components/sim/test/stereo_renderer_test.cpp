// The fast stereo renderer against the per-pixel reference it replaced
// (reference_stereo_renderer.hpp): the same images, up to float rounding, over poses that pan,
// tilt and roll the head, for the pinhole, the bench's 185° fisheye and the simulator's 3.2 rad
// one, in the default flat with its furniture, and after obstacles are placed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/stereo_renderer.hpp"
#include "mavi/sim/world_regions.hpp"
#include "reference_stereo_renderer.hpp"

namespace mavi::sim {
namespace {

const std::string kFlat = std::string(MAVI_SOURCE_DIR) + "/params/worlds/flat.yaml";

// How far images are from their references, the worst over those added: the mean absolute
// difference over all channels (grey levels), and the share of pixels whose largest channel
// difference exceeds kFar.
struct Difference {
  static constexpr int kFar = 16;
  double mean = 0, far_share = 0;
  void add(const RgbImage& a, const RgbImage& b) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    ASSERT_EQ(a.data.size(), b.data.size());
    double sum = 0;
    std::size_t far = 0;
    for (std::size_t i = 0; i < a.data.size(); i += 3) {
      int worst = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        const int d = std::abs(int{a.data[i + c]} - int{b.data[i + c]});
        sum += d;
        worst = std::max(worst, d);
      }
      far += worst > kFar;
    }
    mean = std::max(mean, sum / static_cast<double>(a.data.size()));
    far_share = std::max(far_share, static_cast<double>(far) / (a.data.size() / 3.0));
  }
};

struct Pose {
  double x, y, yaw, height, pan, tilt, roll;
};

// Around the flat: along a corridor, over the bed (its top), by the sofa and the dining table,
// looking down steeply, up at the ceiling, rolled, and upside down.
const Pose kPoses[] = {
    {3.0, 9.5, 0.3, 1.3, -0.6, 0.1, 0.0},   {1.0, 7.25, 0.0, 1.3, 0.0, 0.0, 0.0},
    {2.0, 4.0, -1.2, 1.2, 0.2, 0.5, 0.0},   {4.0, 11.0, 2.0, 1.0, -0.3, 0.2, 0.4},
    {8.0, 9.0, 1.0, 1.3, 0.5, 1.2, -0.3},   {5.0, 5.0, 3.0, 1.4, 0.0, -0.9, 0.2},
    {12.0, 7.2, -2.5, 1.3, 0.8, 0.3, 1.57}, {15.0, 12.0, 0.7, 1.1, -1.0, 0.0, 3.14},
};

CameraModel pinhole() { return {}; }
CameraModel fisheye(double fov) {
  CameraModel camera;
  camera.kind = CameraModel::Kind::kFisheye;
  camera.horizontal_fov = fov;
  return camera;
}

// The worst difference over every pose, left and right.
Difference compare(const OccupancyMap& map, const CameraModel& camera,
                   const std::vector<WorldRegion>& regions) {
  StereoRenderer fast(map, {}, camera, 0.06, regions);
  testing::ReferenceStereoRenderer reference(map, {}, camera, 0.06, regions);
  Difference worst;
  for (const Pose& p : kPoses) {
    const Transform3 head = head_pose(p.x, p.y, p.yaw, {0.05, 0, p.height}, p.pan, p.tilt, p.roll);
    RgbImage fast_left, fast_right, ref_left, ref_right;
    fast.render(head, fast_left, fast_right);
    reference.render(head, ref_left, ref_right);
    worst.add(fast_left, ref_left);
    worst.add(fast_right, ref_right);
  }
  std::printf("mean_abs_difference=%.4f share_over_%d=%.5f\n", worst.mean, Difference::kFar,
              worst.far_share);
  return worst;
}

// The fast renderer works in float where the reference worked in double: a pixel's azimuth bin,
// its height where its ray meets an obstacle and its texture coordinates round differently, so
// now and then a pixel lands across an obstacle's edge or (mostly) across a texture block's. As
// measured: 0.02 % of the pixels differ at all, 0.005 % by more than 16 grey levels; the worst
// image (a level head along the corridor, whose columns each keep one bin, so that one column
// across a bin's edge differs all along) has a mean difference of 0.02 and 0.04 % far off. A
// wrong bin everywhere (one over) gives 1.4 to 3.9 and 3 to 10 %, a floor colour 4 levels off 0.3.
constexpr double kMeanBound = 0.05, kFarBound = 1e-3;

TEST(StereoRendererMatchesReference, PinholeOverPansTiltsAndRolls) {
  const OccupancyMap map = OccupancyMap::load(kFlat);
  const Difference d = compare(map, pinhole(), load_world_regions(kFlat));
  EXPECT_LT(d.mean, kMeanBound);
  EXPECT_LT(d.far_share, kFarBound);
}

TEST(StereoRendererMatchesReference, Fisheye185Degrees) {
  const OccupancyMap map = OccupancyMap::load(kFlat);
  const Difference d = compare(map, fisheye(185 * M_PI / 180), load_world_regions(kFlat));
  EXPECT_LT(d.mean, kMeanBound);
  EXPECT_LT(d.far_share, kFarBound);
}

TEST(StereoRendererMatchesReference, TheSimulatorsFisheyeOf3Point2Radians) {
  const OccupancyMap map = OccupancyMap::load(kFlat);
  const Difference d = compare(map, fisheye(3.2), load_world_regions(kFlat));
  EXPECT_LT(d.mean, kMeanBound);
  EXPECT_LT(d.far_share, kFarBound);
}

TEST(StereoRendererMatchesReference, ObstaclesPlacedBetweenFramesShow) {
  OccupancyMap map = OccupancyMap::load(kFlat);
  const auto regions = load_world_regions(kFlat);
  StereoRenderer fast(map, {}, fisheye(3.2), 0.06, regions);
  const Transform3 head = head_pose(3.0, 9.5, 0.3, {0.05, 0, 1.3}, 0.0, 0.2, 0.0);
  RgbImage before, after, right;
  fast.render(head, before, right);
  // A 0.5 m box 1.5 m ahead: the next frame shows it, as the reference does.
  for (int ix = 0; ix < 10; ++ix) {
    for (int iy = 0; iy < 10; ++iy) {
      const double x = 4.4 + 0.05 * ix, y = 9.7 + 0.05 * iy;
      map.set(static_cast<int>((x - map.origin_x()) / map.resolution()),
              static_cast<int>((y - map.origin_y()) / map.resolution()),
              OccupancyMap::Cell::kOccupied);
    }
  }
  fast.render(head, after, right);
  EXPECT_NE(before.data, after.data);
  testing::ReferenceStereoRenderer reference(map, {}, fisheye(3.2), 0.06, regions);
  RgbImage ref_left, ref_right;
  reference.render(head, ref_left, ref_right);
  Difference d;
  d.add(after, ref_left);
  EXPECT_LT(d.mean, kMeanBound);
  EXPECT_LT(d.far_share, kFarBound);
}

TEST(StereoRendererMatchesReference, AnOpenWorldWithoutWallsAndTheCameraInAWall) {
  // No walls at all within the range (the floor and ceiling go on to the horizon; a low block on
  // the way) and, second, a camera inside an obstacle: both views as the reference draws them.
  OccupancyMap map(1400, 1400, 0.05, -35.0, -35.0);
  for (int ix = 700; ix < 720; ++ix) {
    for (int iy = 690; iy < 710; ++iy) map.set(ix, iy, OccupancyMap::Cell::kOccupied);
  }
  const std::vector<WorldRegion> regions{{"block", {0.0, -0.5, 1.0, 0.5}, 0.4, {200, 40, 40}}};
  for (const CameraModel& camera : {pinhole(), fisheye(3.2)}) {
    StereoRenderer fast(map, {}, camera, 0.06, regions);
    testing::ReferenceStereoRenderer reference(map, {}, camera, 0.06, regions);
    Difference d;
    for (const Transform3& head : {head_pose(-2.0, 0.0, 0.0, {0, 0, 1.2}, 0.0, 0.05, 0.1),
                                   head_pose(0.5, 0.0, 0.0, {0, 0, 1.2}, 0.0, 0.0, 0.0)}) {
      RgbImage a, b, c, e;
      fast.render(head, a, b);
      reference.render(head, c, e);
      d.add(a, c);
      d.add(b, e);
    }
    EXPECT_LT(d.mean, kMeanBound);
    EXPECT_LT(d.far_share, kFarBound);
  }
}

TEST(StereoRendererMatchesReference, WithMoreRegionsThanCellCodes) {
  // The flat's furniture after 130 regions far away: beyond the 125 a cell's code can name, so
  // every piece is looked up when a ray enters it.
  const OccupancyMap map = OccupancyMap::load(kFlat);
  std::vector<WorldRegion> regions;
  for (int i = 0; i < 130; ++i) {
    regions.push_back({"far", {1000.0 + i, 0, 1000.5 + i, 1}, 1.0, {10, 20, 30}});
  }
  for (const WorldRegion& r : load_world_regions(kFlat)) regions.push_back(r);
  const Difference d = compare(map, pinhole(), regions);
  EXPECT_LT(d.mean, kMeanBound);
  EXPECT_LT(d.far_share, kFarBound);
}

TEST(StereoRendererInput, RejectsAnEmptyImageOddAzimuthBinsOrTooWideALens) {
  const OccupancyMap map(10, 10, 0.05, 0, 0);
  CameraModel empty;
  empty.width = 0;
  EXPECT_THROW(StereoRenderer(map, {}, empty, 0.06), std::invalid_argument);
  SceneOptions scene;
  scene.azimuth_bins = 0;
  EXPECT_THROW(StereoRenderer(map, scene, pinhole(), 0.06), std::invalid_argument);
  CameraModel wide;
  wide.horizontal_fov = 3.2;  // a pinhole cannot
  EXPECT_THROW(StereoRenderer(map, {}, wide, 0.06), std::invalid_argument);
  EXPECT_THROW(StereoRenderer(map, {}, fisheye(7.0), 0.06), std::invalid_argument);
  scene.azimuth_bins = 8190;  // not a whole number per quadrant
  EXPECT_THROW(StereoRenderer(map, scene, pinhole(), 0.06), std::invalid_argument);
}

}  // namespace
}  // namespace mavi::sim
