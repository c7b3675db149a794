#pragma once
// A planar pose of the base: position (m) and heading (rad) in some frame, which every use names
// (the map frame for requests and results, the grid frame inside the planner).
namespace mavi::planner {

struct Pose2D {
  double x = 0, y = 0, yaw = 0;
};

}  // namespace mavi::planner
