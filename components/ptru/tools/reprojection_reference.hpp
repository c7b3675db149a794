#pragma once
// The re-projection as it was first written (by hand, per pixel, in double precision): the
// yardstick the OpenCV implementation (reprojection.hpp) is tested and benchmarked against, kept
// out of the library. Same conventions and arguments as mavi::ptru::reproject: each display
// pixel's ray is turned into the capture camera's optical frame, projected (pinhole: x/z; fisheye:
// equidistant, r = f θ, nothing beyond half the image's width over f), and sampled bilinearly,
// the source's edge pixels repeated half a pixel beyond it; what falls outside is black. Returns
// the uncovered share, counted pixel by pixel. No checks: `source` must hold camera's pixels.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "mavi/ptru/reprojection.hpp"

namespace mavi::ptru::reference {

double reproject(const std::vector<std::uint8_t>& source, const Intrinsics& camera,
                 const Eigen::Quaterniond& capture, const Eigen::Quaterniond& display,
                 const Intrinsics& view, std::vector<std::uint8_t>& out);

// A picture taken by the camera `k` with the head at `head`, of a world of light around it: every
// pixel's ray (pinhole, or equidistant fisheye) in the head frame, turned into the world, gets
// `world`'s colour for that direction (rotation only, no parallax: what re-projection assumes).
// rgb8, row-major: the pictures the tests and the benchmark re-project.
using WorldLight = std::function<std::array<std::uint8_t, 3>(const Vec3& direction)>;
std::vector<std::uint8_t> render_world(const Intrinsics& k, const Eigen::Quaterniond& head,
                                       const WorldLight& world);

}  // namespace mavi::ptru::reference
