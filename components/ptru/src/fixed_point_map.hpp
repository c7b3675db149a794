#pragma once
// One display row of OpenCV's fixed-point remap maps from the picture positions of its pixels (the
// fisheye's and the pinhole's maps, fisheye_map.cpp and pinhole_map.cpp, private to the library).
#include <opencv2/imgproc.hpp>

// On x86-64 the per-pixel loops of the maps are compiled twice, for AVX2 and for the baseline
// (SSE2), and the one the processor runs is chosen when the program starts (GCC's and Clang's
// function multi-versioning): AVX2's eight lanes and packing instructions take the fisheye's map
// from 0.36 to 0.17 ms for a 640 × 480 view. Elsewhere they are compiled once.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define MAVI_PTRU_AVX2_AND_BASELINE __attribute__((target_clones("avx2", "default")))
#else
#define MAVI_PTRU_AVX2_AND_BASELINE
#endif

namespace mavi::ptru::detail {

// OpenCV's fixed-point maps (what cv::convertMaps makes of float maps, and what cv::remap uses
// inside anyway): the integer pixel in a CV_16SC2 map, the fraction in 1/32 in a CV_16UC1 map,
// row-major index (y fraction · 32 + x fraction) into its table of bilinear weights.
constexpr int kFractionBits = cv::INTER_BITS, kFractions = 1 << kFractionBits;
// A map entry for a display pixel without picture: two pixels off the picture, so that remap's
// BORDER_CONSTANT gives black for all four taps.
constexpr short kOff = -2;
// No bound, for a test that is not wanted (finite: the comparisons stay plain).
constexpr float kUnbounded = 1e30f;

// Which pixels of a row are covered, besides those outside [first, last]: those whose position
// lies in [lo_x, hi_x] × [lo_y, hi_y] and within the circle |((x − cx) · ifx, (y − cy) · ify)|² ≤
// radius2. A covered pixel's position is clamped to [0, right] × [0, bottom], the picture's edge
// pixels' centres (the reference's clamped taps give the same for the half pixel beyond).
struct RowCoverage {
  float right, bottom;
  float lo_x, hi_x, lo_y, hi_y;
  float cx, cy, ifx, ify, radius2;
};

// A display row's n map entries; its picture positions lie at t ∈ [0, 1) between `above` and
// `below` (the same arrays twice and t = 0 for positions given). Returns how many are covered. One
// loop without branches (a mask selects an uncovered pixel's entries) over pointers that do not
// alias, so that it vectorizes; on x86-64 compiled for AVX2 and the baseline, chosen at start-up.
int write_map_row(const RowCoverage& coverage, const float* above_su, const float* below_su,
                  const float* above_sv, const float* below_sv, float t, int first, int last, int n,
                  short* xy, unsigned short* frac);

}  // namespace mavi::ptru::detail
