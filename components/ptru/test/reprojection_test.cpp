#include <gtest/gtest.h>

#include <cmath>

#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/reprojection.hpp"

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

std::vector<std::uint8_t> render(const Intrinsics& k, const Eigen::Quaterniond& head) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(k.width) * k.height * 3);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      double x = (u - k.cx) / k.fx, y = (v - k.cy) / k.fy, z = 1;
      if (k.fisheye) {
        const double theta = std::hypot(x, y), s = theta > 1e-12 ? std::sin(theta) / theta : 1;
        x *= s;
        y *= s;
        z = std::cos(theta);
      }
      const Vec3 world = rotate(head, {z, -x, -y});  // optical to head frame, then to the world
      const auto c = colour(world);
      for (int ch = 0; ch < 3; ++ch)
        img[(static_cast<std::size_t>(v) * k.width + u) * 3 + ch] = c[static_cast<std::size_t>(ch)];
    }
  }
  return img;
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
