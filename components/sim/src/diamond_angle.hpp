#pragma once
// A "diamond angle": a monotonic stand-in for atan2 over [0, 4) with one division and no
// trigonometry — every pixel looks its azimuth up, so this is on the hot path. Quadrant by
// quadrant, with a = |dx|, b = |dy|, as the renderer this one replaced computed it:
//
//   dx ≥ 0, dy ≥ 0: b/(a + b)      dx < 0, dy ≥ 0: 1 + a/(a + b)
//   dx < 0, dy < 0: 2 + b/(a + b)  dx ≥ 0, dy < 0: 3 + a/(a + b)
//
// The renderer's azimuth bins are uniform in this measure, not quite in angle: dp/dθ =
// 1/(cos θ + sin θ)² in the first quadrant, so a bin is twice as wide along a diagonal as along
// an axis.
namespace mavi::sim::render {

// The pixels compute it in row_kernels.hpp; here its inverse, the direction of a diamond angle
// (not normalised), for the bins' centres.
inline void diamond_direction(double p, double& dx, double& dy) {
  if (p < 1) {
    dx = 1 - p, dy = p;
  } else if (p < 2) {
    dx = 1 - p, dy = 2 - p;
  } else if (p < 3) {
    dx = p - 3, dy = 2 - p;
  } else {
    dx = p - 3, dy = p - 4;
  }
}

}  // namespace mavi::sim::render
