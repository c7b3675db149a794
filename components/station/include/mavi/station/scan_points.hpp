#pragma once
// The scan as the page draws it on the map (PROTOCOL.md `scan`): each valid beam's end point in
// `map`, through the laser's mount in base_link and the robot's pose in map, rounded to the
// centimetre (the page draws pixels of a few cm; a shorter text per scan). Pure.
#include <vector>

namespace mavi::station {

struct Pose2D {
  double x = 0, y = 0, yaw = 0;
};

// [x0, y0, x1, y1, ...] in map. Beams outside [range_min, range_max] or not finite are left out;
// with more than max_points valid beams, every k-th is kept (k the smallest that fits).
std::vector<double> scan_points_in_map(const std::vector<float>& ranges, double angle_min,
                                       double angle_increment, double range_min, double range_max,
                                       const Pose2D& laser_in_base, const Pose2D& base_in_map,
                                       std::size_t max_points = 720);

}  // namespace mavi::station
