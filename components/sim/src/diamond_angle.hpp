#pragma once
// A "diamond angle": a monotonic stand-in for atan2 over [0, 4) with one division and no
// trigonometry — every pixel looks its azimuth up, so this is on the hot path. Quadrant by
// quadrant, with a = |dx|, b = |dy|:
//
//   dx ≥ 0, dy ≥ 0: b/(a + b)      dx < 0, dy ≥ 0: 1 + a/(a + b)
//   dx < 0, dy < 0: 2 + b/(a + b)  dx ≥ 0, dy < 0: 3 + a/(a + b)
//
// The renderer's azimuth bins are uniform in this measure (not quite in angle: they are up to
// 1.41 × finer along the diagonals).
namespace mavi::sim::render {

inline double diamond_angle(double dx, double dy) {
  if (dy >= 0) return dx >= 0 ? dy / (dx + dy + 1e-300) : 1 - dx / (-dx + dy);
  return dx < 0 ? 2 - dy / (-dx - dy) : 3 + dx / (dx - dy);
}

// The direction of a diamond angle (the inverse of the above, not normalised).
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
