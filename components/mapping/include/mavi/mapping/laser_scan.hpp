#pragma once
// A laser scan with the odometry at its time, and the two things done with one: its end points
// for matching, and its beams written into a map.
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/scan_matcher.hpp"
#include "mavi/mapping/tiled_map.hpp"

namespace mavi::mapping {

struct ScanInput {
  double stamp = 0;
  Pose2D odom;                                               // robot pose in the odometry frame
  Pose2D laser_offset;                                       // laser pose in the robot frame
  double angle_min = 0, angle_increment = 0, max_range = 0;  // readings >= max_range: no return
  std::vector<float> ranges;
};

struct BeamLimits {
  double min_range = 0.05;     // m; shorter readings are dropped
  double usable_range = 15.0;  // m; longer readings only clear space up to here
  // A beam without a return (+inf, or at max_range) clears up to usable_range or the sensor's
  // max_range, the shorter, when this is on.
  bool clear_on_no_return = false;
};

// The returns within the usable range as points in the robot frame, every k-th beam when there
// are more than `max_points`; `range_offset` is added to each range (see SlamParams).
std::vector<ScanPoint> scan_points(const ScanInput& scan, const BeamLimits& limits, int max_points,
                                   double range_offset = 0.0);

// Writes the scan's beams into the map from the robot pose `pose` and refreshes its levels.
void insert_scan(TiledMap& map, const Pose2D& pose, const ScanInput& scan,
                 const BeamLimits& limits);

}  // namespace mavi::mapping
