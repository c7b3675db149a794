#include "fixed_point_map.hpp"

#include <algorithm>

namespace mavi::ptru::detail {

MAVI_PTRU_AVX2_AND_BASELINE
int write_map_row(const RowCoverage& coverage, const float* __restrict above_su,
                  const float* __restrict below_su, const float* __restrict above_sv,
                  const float* __restrict below_sv, float t, int first, int last, int n,
                  short* __restrict xy, unsigned short* __restrict frac) {
  const float right = coverage.right, bottom = coverage.bottom;
  const float lo_x = coverage.lo_x, hi_x = coverage.hi_x, lo_y = coverage.lo_y,
              hi_y = coverage.hi_y;
  const float cx = coverage.cx, cy = coverage.cy, ifx = coverage.ifx, ify = coverage.ify,
              radius2 = coverage.radius2;
  int covered = 0;
  for (int u = 0; u < n; ++u) {
    const float x = above_su[u] + (below_su[u] - above_su[u]) * t;
    const float y = above_sv[u] + (below_sv[u] - above_sv[u]) * t;
    const float ex = (x - cx) * ifx, ey = (y - cy) * ify;
    const int in = static_cast<int>(u >= first) & static_cast<int>(u <= last) &
                   static_cast<int>(x >= lo_x) & static_cast<int>(x <= hi_x) &
                   static_cast<int>(y >= lo_y) & static_cast<int>(y <= hi_y) &
                   static_cast<int>(ex * ex + ey * ey <= radius2);
    const int mask = -in;  // all ones when covered
    // Rounded to the nearest 1/32 as convertMaps does. The clamp's order takes a position that
    // is not a number (an uncovered pixel's, 0 / 0) to 0: its entry is masked, but the conversion
    // must be of a number.
    const int ix = static_cast<int>(std::min(std::max(0.0f, x), right) * kFractions + 0.5f);
    const int iy = static_cast<int>(std::min(std::max(0.0f, y), bottom) * kFractions + 0.5f);
    xy[2 * u] = static_cast<short>(((ix >> kFractionBits) & mask) | (kOff & ~mask));
    xy[2 * u + 1] = static_cast<short>(((iy >> kFractionBits) & mask) | (kOff & ~mask));
    frac[u] = static_cast<unsigned short>(
        ((iy & (kFractions - 1)) * kFractions + (ix & (kFractions - 1))) & mask);
    covered += in;
  }
  return covered;
}

}  // namespace mavi::ptru::detail
