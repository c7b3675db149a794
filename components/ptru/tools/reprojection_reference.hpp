#pragma once
// The re-projection as it was first written (by hand, per pixel, in double precision): the
// yardstick the OpenCV implementation (reprojection.hpp) is tested and benchmarked against, kept
// out of the library. Same conventions and arguments as mavi::ptru::reproject: each display
// pixel's ray is turned into the capture camera's optical frame, projected (pinhole: x/z; fisheye:
// equidistant, r = f θ, nothing beyond half the image's width over f), and sampled bilinearly,
// the source's edge pixels repeated half a pixel beyond it; what falls outside is black. Returns
// the uncovered share, counted pixel by pixel. No checks: `source` must hold camera's pixels.
#include <cstdint>
#include <vector>

#include "mavi/ptru/reprojection.hpp"

namespace mavi::ptru::reference {

double reproject(const std::vector<std::uint8_t>& source, const Intrinsics& camera,
                 const Eigen::Quaterniond& capture, const Eigen::Quaterniond& display,
                 const Intrinsics& view, std::vector<std::uint8_t>& out);

}  // namespace mavi::ptru::reference
