#pragma once
// The robot's footprint for collision checking: a rectangle centred on the base (MAVI's is a
// 0.42 m × 0.42 m square) that must stay at least `margin_m` from every obstacle.
//
// The two radii bracket the footprint at any heading: the inscribed disc lies inside it and the
// circumscribed disc contains it, so the distance transform decides most states with one look-up
// (PlanningMap::valid) and only states in between need the footprint itself.
#include <algorithm>
#include <cmath>

namespace mavi::planner {

struct Footprint {
  double length_m = 0.42;  // along the base's x axis
  double width_m = 0.42;   // along its y axis
  double margin_m = 0.05;  // safety margin beyond the footprint

  double inscribed_radius() const { return 0.5 * std::min(length_m, width_m); }
  double circumscribed_radius() const { return 0.5 * std::hypot(length_m, width_m); }
  // The width of the footprint grown by the margin, passing straight (heading across the gap):
  // the narrowest gap it can pass in the continuous model is this wide.
  double inflated_width() const { return std::min(length_m, width_m) + 2 * margin_m; }
};

}  // namespace mavi::planner
