#pragma once
// A planar pose of the base: position (m) and heading (rad) in some frame, which every use names
// (the map frame for requests and results, the grid frame inside the planner).
#include <cmath>

namespace mavi::planner {

// The angle brought into (−π, π].
inline double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

struct Pose2D {
  double x = 0, y = 0, yaw = 0;
};

}  // namespace mavi::planner
