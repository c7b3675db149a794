#pragma once
// The pinhole's re-projection map (reprojection.cpp's, private to the library): for each display
// pixel of a pinhole view, where its ray lands in a pinhole picture, as OpenCV's fixed-point remap
// maps, over the covered pixels' bounding box only. How and how exactly: pinhole_map.cpp.
#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <functional>

#include "mavi/ptru/reprojection.hpp"

namespace mavi::ptru::detail {

struct PinholeMap {
  std::size_t covered = 0;  // how many display pixels the picture covers (exactly)
  cv::Rect box;             // their bounding box in the view; empty when none is
};

// `h` is the homography from a display pixel (u, v, 1) to the picture's, homogeneous, its third
// row the ray's depth. Fills `map_xy` (CV_16SC2: the integer pixel) and `map_frac` (CV_16UC1: the
// fraction in 1/32 px, y · 32 + x) for cv::remap over the box: the map's (x, y) is the view's
// (box.x + x, box.y + y); a pixel of the box without picture is sent two pixels off the picture,
// black with BORDER_CONSTANT. The maps are left as they were when the box is empty. The map's
// rows are made in strips of a few; `strip_made(box, first, end)`, when given, is called after
// each (rows [first, end) of the map), so that the caller can use them while they are in the cache.
PinholeMap pinhole_map(const Intrinsics& cam, const Eigen::Matrix3d& h, const Intrinsics& view,
                       cv::Mat& map_xy, cv::Mat& map_frac,
                       const std::function<void(const cv::Rect&, int, int)>& strip_made = {});

}  // namespace mavi::ptru::detail
