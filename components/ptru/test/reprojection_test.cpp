#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <stdexcept>

#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/reprojection.hpp"
#include "reprojection_reference.hpp"

namespace mavi::ptru {
namespace {

// A world of light around the head: a smooth colour for every direction (rotation only, no
// parallax: what re-projection assumes).
std::array<std::uint8_t, 3> colour(const Vec3& d) {
  const double az = std::atan2(d[1], d[0]), el = std::atan2(d[2], std::hypot(d[0], d[1]));
  return {static_cast<std::uint8_t>(128 + 100 * std::sin(6 * az)),
          static_cast<std::uint8_t>(128 + 100 * std::sin(5 * el + az)),
          static_cast<std::uint8_t>(128 + 100 * std::cos(3 * az - 4 * el))};
}

// Sharper: squares of 3° with their own colours over it, so that sampling errors show.
std::array<std::uint8_t, 3> checkered(const Vec3& d) {
  const double az = std::atan2(d[1], d[0]), el = std::atan2(d[2], std::hypot(d[0], d[1]));
  const double square = 3 * M_PI / 180;
  const int i = static_cast<int>(std::floor(az / square)),
            j = static_cast<int>(std::floor(el / square));
  std::array<std::uint8_t, 3> c = colour(d);
  for (int k = 0; k < 3; ++k) {
    const int shade = ((i * 7 + j * 13 + k * 5) % 9 + 9) % 9 * 12 - 48;
    c[static_cast<std::size_t>(k)] =
        static_cast<std::uint8_t>(std::clamp(c[static_cast<std::size_t>(k)] + shade, 0, 255));
  }
  return c;
}

std::vector<std::uint8_t> render(const Intrinsics& k, const Eigen::Quaterniond& head,
                                 const reference::WorldLight& world = colour) {
  return reference::render_world(k, head, world);
}

double mean_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); i += 3) {
    if (a[i] == 0 && a[i + 1] == 0 && a[i + 2] == 0) continue;  // not covered
    for (int c = 0; c < 3; ++c) sum += std::fabs(double(a[i + c]) - double(b[i + c]));
    n += 3;
  }
  return n ? sum / n : 1e9;
}

TEST(Reprojection, APictureTurnedToAnotherOrientationMatchesThePictureTakenThere) {
  const Eigen::Quaterniond capture = orientation_of({0.3, 0.1, 0.05}),
                           display = orientation_of({0.45, -0.05, -0.05});
  const Intrinsics view = Intrinsics::pinhole(160, 120, 1.2);
  const std::vector<std::uint8_t> truth = render(view, display);
  // Pinhole: the homography.
  const Intrinsics pinhole = Intrinsics::pinhole(200, 150, 1.6);
  std::vector<std::uint8_t> out;
  const double uncovered =
      reproject(render(pinhole, capture), pinhole, capture, display, view, out);
  EXPECT_LT(uncovered, 0.05);
  EXPECT_LT(mean_difference(out, truth), 2.0);
  // Fisheye: the remap.
  Intrinsics fisheye;
  fisheye.width = fisheye.height = 200;
  fisheye.fx = fisheye.fy = 100 / (M_PI / 2);  // 180° across the image
  fisheye.cx = fisheye.cy = 99.5;
  fisheye.fisheye = true;
  EXPECT_LT(reproject(render(fisheye, capture), fisheye, capture, display, view, out), 0.001);
  EXPECT_LT(mean_difference(out, truth), 3.0);
  // Without the turn the difference is large: the test can fail.
  reproject(render(pinhole, capture), pinhole, capture, capture, view, out);
  EXPECT_GT(mean_difference(out, truth), 10.0);
}

TEST(Reprojection, WhatTheCameraDidNotSeeIsBlackAndCounted) {
  const Intrinsics cam = Intrinsics::pinhole(100, 100, 0.8),
                   view = Intrinsics::pinhole(100, 100, 0.8);
  std::vector<std::uint8_t> out;
  const double uncovered =
      reproject(render(cam, {1, 0, 0, 0}), cam, {1, 0, 0, 0}, about_z(0.4), view, out);
  EXPECT_GT(uncovered, 0.4);
  EXPECT_LT(uncovered, 0.6);
  EXPECT_EQ(reproject(render(cam, {1, 0, 0, 0}), cam, {1, 0, 0, 0}, about_z(M_PI), view, out), 1.0)
      << "looking backwards";
  // A fisheye of 180° sees no ray from behind its plane, even where its image's corners are.
  Intrinsics fisheye;
  fisheye.width = fisheye.height = 100;
  fisheye.fx = fisheye.fy = 50 / (M_PI / 2);
  fisheye.cx = fisheye.cy = 49.5;
  fisheye.fisheye = true;
  const double behind =
      reproject(render(fisheye, {1, 0, 0, 0}), fisheye, {1, 0, 0, 0}, about_z(M_PI / 2), view, out);
  EXPECT_GT(behind, 0.3);
  EXPECT_LT(behind, 0.7);
}

}  // namespace
}  // namespace mavi::ptru

namespace mavi::ptru {
namespace {

TEST(Reprojection, TheViewRotationTurnsTheCapturesOpticalFrameToTheDisplays) {
  const Eigen::Quaterniond capture = orientation_of({0.3, -0.2, 0.1});
  const Eigen::Quaterniond same = view_rotation(capture, capture);
  EXPECT_NEAR(same.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
  // The head turned left by a (about its own z, up) since the capture: the view's line of sight
  // (optical z) lies to the capture camera's left (optical −x), its down (optical y) unchanged.
  const double a = 0.4;
  const Eigen::Quaterniond view = view_rotation(capture, capture * about_z(a));
  const Vec3 sight = rotate(view, {0, 0, 1}), down = rotate(view, {0, 1, 0});
  EXPECT_NEAR(sight[0], -std::sin(a), 1e-12);
  EXPECT_NEAR(sight[1], 0.0, 1e-12);
  EXPECT_NEAR(sight[2], std::cos(a), 1e-12);
  EXPECT_NEAR(down[1], 1.0, 1e-12);
  // Tilted down (about its y, left) instead: the line of sight goes to optical +y.
  const Vec3 lower = rotate(view_rotation(capture, capture * about_y(a)), {0, 0, 1});
  EXPECT_NEAR(lower[1], std::sin(a), 1e-12);
  EXPECT_NEAR(lower[2], std::cos(a), 1e-12);
}

}  // namespace
}  // namespace mavi::ptru

namespace mavi::ptru {
namespace {

// The OpenCV re-projection against the per-pixel double-precision loop it replaced: the same view
// within a grey level on average, the same uncovered share.
struct Comparison {
  double mean_abs = 0;       // grey levels, over every byte of the view
  double uncovered = 0;      // the OpenCV implementation's
  double uncovered_ref = 0;  // the reference's
};

double mean_abs_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / static_cast<double>(a.size());
}

Comparison compare(const Intrinsics& cam, const Eigen::Quaterniond& capture,
                   const Eigen::Quaterniond& display, const Intrinsics& view) {
  const std::vector<std::uint8_t> picture = render(cam, capture, checkered);
  std::vector<std::uint8_t> out, expected;
  Comparison c;
  c.uncovered = reproject(picture, cam, capture, display, view, out);
  c.uncovered_ref = reference::reproject(picture, cam, capture, display, view, expected);
  c.mean_abs = mean_abs_difference(out, expected);
  return c;
}

Intrinsics fisheye_of(int width, int height, double fov) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = (width / 2.0) / (fov / 2);
  k.cx = width / 2.0 - 0.5;
  k.cy = height / 2.0 - 0.5;
  k.fisheye = true;
  return k;
}

// Head turns between capture and display: small ones as the head makes them in a frame or two,
// a large one with roll, and ones that leave much of the view without picture.
const std::vector<Vec3> kTurns = {{0.01, 0.02, -0.01}, {0.0, 0.08, 0.05}, {0.05, -0.1, 0.12},
                                  {0.3, 0.25, -0.4},   {0.0, 0.0, 0.9},   {0.1, 0.7, 0.0},
                                  {0.0, -0.2, 1.6}};

TEST(Reprojection, PinholeMatchesTheHandWrittenReferenceWithinOneGreyLevel) {
  const Intrinsics cam = Intrinsics::pinhole(640, 480, 1.6),
                   view = Intrinsics::pinhole(400, 400, 1.6);
  const Eigen::Quaterniond capture = orientation_of({0.3, 0.1, 0.05});
  for (const Vec3& turn : kTurns) {
    const Comparison c = compare(cam, capture, capture * exp_map(turn), view);
    EXPECT_LE(c.mean_abs, 1.0) << turn[0] << " " << turn[1] << " " << turn[2];
    // Both count the same pixels (the interval of each row is exact): at most a tie apart.
    EXPECT_NEAR(c.uncovered, c.uncovered_ref, 1e-4) << turn[0] << " " << turn[1] << " " << turn[2];
  }
  // A turn of 1.6 rad about the line of sight and sideways leaves most of the view uncovered, and
  // one of π about the vertical all of it.
  EXPECT_GT(compare(cam, capture, capture * exp_map(kTurns.back()), view).uncovered, 0.3);
  const Comparison behind = compare(cam, capture, capture * about_z(M_PI), view);
  EXPECT_EQ(behind.uncovered, 1.0);
  EXPECT_EQ(behind.mean_abs, 0.0);
}

TEST(Reprojection, FisheyeMatchesTheHandWrittenReferenceWithinOneGreyLevel) {
  // The robot's lenses (params/robot.yaml: 3.2 rad) and one with a wider field than the map's
  // interpolation covers (300°: beyond θ = 2.5 rad it is computed pixel by pixel).
  const Intrinsics view = Intrinsics::pinhole(400, 400, 1.6);
  const Eigen::Quaterniond capture = orientation_of({-0.2, 0.15, 0.0});
  for (const Intrinsics& cam :
       {fisheye_of(640, 480, 3.2), fisheye_of(400, 400, 300 * M_PI / 180)}) {
    for (const Vec3& turn : kTurns) {
      const Comparison c = compare(cam, capture, capture * exp_map(turn), view);
      EXPECT_LE(c.mean_abs, 1.0) << cam.width << ": " << turn[0] << " " << turn[1] << " "
                                 << turn[2];
      EXPECT_NEAR(c.uncovered, c.uncovered_ref, 0.001)
          << cam.width << ": " << turn[0] << " " << turn[1] << " " << turn[2];
    }
  }
  // Looking sideways out of the 183° lens: its edge crosses the view.
  const Comparison edge = compare(fisheye_of(640, 480, 3.2), capture, capture * about_z(1.5), view);
  EXPECT_GT(edge.uncovered_ref, 0.2);
  EXPECT_NEAR(edge.uncovered, edge.uncovered_ref, 0.001);
  EXPECT_LE(edge.mean_abs, 1.0);
  // Backwards through the 300° lens: around its blind spot, where the map is computed per pixel
  // and cells with no light at all are black.
  const Comparison blind =
      compare(fisheye_of(400, 400, 300 * M_PI / 180), capture, capture * about_z(M_PI), view);
  EXPECT_GT(blind.uncovered_ref, 0.05);
  EXPECT_LT(blind.uncovered_ref, 0.95);
  EXPECT_NEAR(blind.uncovered, blind.uncovered_ref, 0.001);
  EXPECT_LE(blind.mean_abs, 1.0);
}

TEST(Reprojection, TheOtherEyeOfAPairReusesTheFisheyeMapButNotThePicture) {
  const Intrinsics cam = fisheye_of(320, 240, 3.2), view = Intrinsics::pinhole(200, 200, 1.6);
  const Eigen::Quaterniond capture = orientation_of({0.2, -0.1, 0.0}),
                           display = capture * exp_map({0.02, 0.1, -0.05});
  const auto left = render(cam, capture), right = render(cam, capture * about_z(0.05), checkered);
  std::vector<std::uint8_t> scratch, alone, paired, next, expected;
  // The right eye on its own (the call before it had another turn: its map is made afresh)...
  reproject(left, cam, capture, display * about_y(0.3), view, scratch);
  const double uncovered = reproject(right, cam, capture, display, view, alone);
  // ...and after the left eye, as mavi::HeadsetView calls them: the same view of its own picture.
  reproject(left, cam, capture, display, view, scratch);
  EXPECT_EQ(reproject(right, cam, capture, display, view, paired), uncovered);
  EXPECT_EQ(paired, alone);
  EXPECT_GT(mean_abs_difference(paired, scratch), 10.0) << "not the left eye's view";
  // A new turn, or another lens, is not served the old map.
  const Eigen::Quaterniond turned = display * about_x(0.2);
  reproject(right, cam, capture, turned, view, next);
  reference::reproject(right, cam, capture, turned, view, expected);
  EXPECT_LE(mean_abs_difference(next, expected), 1.0);
  Intrinsics narrower = cam;
  narrower.fx = narrower.fy = cam.fx * 1.5;
  const auto narrow_picture = render(narrower, capture);
  reproject(narrow_picture, narrower, capture, turned, view, next);
  reference::reproject(narrow_picture, narrower, capture, turned, view, expected);
  EXPECT_LE(mean_abs_difference(next, expected), 1.0);
}

TEST(Reprojection, TheOtherEyeOfAPinholePairReusesTheMapButNotThePicture) {
  // The first eye's map is remapped strip by strip as it is made, the second eye's all at once:
  // both must be the view a fresh map gives. A roll leaves uncovered corners inside the map's box.
  const Intrinsics cam = Intrinsics::pinhole(320, 240, 1.6),
                   view = Intrinsics::pinhole(200, 150, 1.6);
  const Eigen::Quaterniond capture = orientation_of({0.2, -0.1, 0.0}),
                           display = capture * exp_map({0.3, 0.15, -0.1});
  const auto left = render(cam, capture), right = render(cam, capture, checkered);
  std::vector<std::uint8_t> scratch, alone, paired, expected;
  reproject(left, cam, capture, display * about_y(0.3), view, scratch);
  const double uncovered = reproject(right, cam, capture, display, view, alone);
  EXPECT_GT(uncovered, 0.02);
  reproject(left, cam, capture, display, view, scratch);
  EXPECT_EQ(reproject(right, cam, capture, display, view, paired), uncovered);
  EXPECT_EQ(paired, alone);
  EXPECT_GT(mean_abs_difference(paired, scratch), 10.0) << "not the left eye's view";
  EXPECT_NEAR(reference::reproject(right, cam, capture, display, view, expected), uncovered, 1e-4);
  EXPECT_LE(mean_abs_difference(paired, expected), 1.0);
}

TEST(Reprojection, KeepsTheOutputsStorageWhenItHasTheViewsSize) {
  const Intrinsics cam = Intrinsics::pinhole(320, 240, 1.6),
                   view = Intrinsics::pinhole(200, 150, 1.2);
  const Intrinsics fisheye = fisheye_of(320, 240, 3.2);
  const Eigen::Quaterniond capture = orientation_of({0.1, 0.0, 0.0});
  const auto pinhole_picture = render(cam, capture), fisheye_picture = render(fisheye, capture);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(view.width) * view.height * 3, 7);
  const std::uint8_t* storage = out.data();
  reproject(pinhole_picture, cam, capture, capture * about_z(0.3), view, out);
  EXPECT_EQ(out.data(), storage);
  reproject(fisheye_picture, fisheye, capture, capture * about_y(0.2), view, out);
  EXPECT_EQ(out.data(), storage);
  // And every byte is the view's: none of the 7s it held is left in the black.
  std::vector<std::uint8_t> fresh;
  reproject(fisheye_picture, fisheye, capture, capture * about_y(0.2), view, fresh);
  EXPECT_EQ(out, fresh);
}

TEST(Reprojection, RejectsWhatIsNotAPictureOrACamera) {
  const Intrinsics cam = Intrinsics::pinhole(64, 48, 1.2), view = Intrinsics::pinhole(32, 32, 1.0);
  const std::vector<std::uint8_t> picture = render(cam, {1, 0, 0, 0});
  std::vector<std::uint8_t> out(5, 9);
  const Eigen::Quaterniond id{1, 0, 0, 0};
  EXPECT_THROW(reproject(std::vector<std::uint8_t>(picture.begin(), picture.end() - 3), cam, id, id,
                         view, out),
               std::invalid_argument);
  Intrinsics no_focal = cam;
  no_focal.fx = 0;
  EXPECT_THROW(reproject(picture, no_focal, id, id, view, out), std::invalid_argument);
  Intrinsics empty = view;
  empty.width = 0;
  EXPECT_THROW(reproject(picture, cam, id, id, empty, out), std::invalid_argument);
  Intrinsics nan = view;
  nan.cx = std::nan("");
  EXPECT_THROW(reproject(picture, cam, id, id, nan, out), std::invalid_argument);
  EXPECT_THROW(reproject(picture, cam, {0, 0, 0, 0}, id, view, out), std::invalid_argument);
  EXPECT_EQ(out, std::vector<std::uint8_t>(5, 9)) << "left as it was";
  EXPECT_NO_THROW(reproject(picture, cam, id, id, view, out));
}

}  // namespace
}  // namespace mavi::ptru
