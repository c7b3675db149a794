#pragma once
// A picture of the simulation from above, for a person to look at: the map (free white, obstacles
// black, unknown grey), the robot's footprint and heading (blue), the lidar's beams from the true
// pose (red dots where they hit), and the ultrasonic cones with their last readings (green).
#include <string>

#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/robot_body.hpp"
#include "mavi/sim/sim_world.hpp"

namespace mavi::sim {

struct TopDownOptions {
  int pixels_per_cell = 2;
  int lidar_beams = 400;
  double lidar_range = 12.0;
};

// Writes the picture as a PNG; false (and nothing written) if the file cannot be written. The
// footprint and the sensors' mounts are the body's (robot_body.hpp), the cones' width and range
// the world's.
bool write_top_down_png(const std::string& path, const OccupancyMap& map,
                        const SimWorld::Snapshot& state, const SimWorldOptions& world,
                        const RobotBody& body, const TopDownOptions& options = {});

}  // namespace mavi::sim
