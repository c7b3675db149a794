#pragma once
// The fisheye's re-projection map (reprojection.cpp's, private to the library): for each display
// pixel of a pinhole view, where its ray lands in an equidistant picture, as OpenCV's fixed-point
// remap maps. How and how exactly: fisheye_map.cpp.
#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <cstddef>

#include "mavi/ptru/reprojection.hpp"

namespace mavi::ptru::detail {

// `m` takes a display ray (ox, oy, 1) into the camera's optical frame. Fills `map_xy` (CV_16SC2:
// the integer pixel) and `map_frac` (CV_16UC1: the fraction in 1/32 px, y · 32 + x) for
// cv::remap, view.height × view.width; a pixel without light is sent two pixels off the picture,
// black with BORDER_CONSTANT. Returns how many pixels the picture covers.
std::size_t fisheye_map(const Intrinsics& cam, const Eigen::Matrix3d& m, const Intrinsics& view,
                        cv::Mat& map_xy, cv::Mat& map_frac);

}  // namespace mavi::ptru::detail
