#pragma once
// The collision monitor: the last check on every velocity command, whatever its source
// (teleoperation, navigation), against what the lidar and the ultrasonic sensors see now.
//
// As Nav2's collision monitor in its "approach" mode: the command is followed forward for
// `horizon_s` as a constant twist (exactly: the base moves on a circular arc); if an obstacle
// point comes within `stop_margin` of the footprint (a distance: the zone has round corners)
// after t_c, the command is scaled
// by t_c / horizon_s, so that the base slows as it closes in and the time to contact stays
// `horizon_s`; below `min_scale` it stops. Points within `slow_margin` of the footprint now cap
// the scale at `slow_factor`. A base already closer than the stop margin may only move so that
// its clearance grows (backing out of a corner), slowly.
#include <string>
#include <vector>

#include "mavi/geometry/pose2d.hpp"  // Twist2D

namespace mavi::collision_monitor {

// The base's command (m/s, m/s, rad/s in base_link) is the shared mavi::Twist2D.
struct ObstaclePoint {
  double x, y;         // m, in base_link
  const char* source;  // "lidar", "ultrasonic_3", …: for the reason given
};

struct CollisionMonitorParams {
  // The footprint about base_link (mavi::CollisionMonitor takes it from the robot description:
  // MAVI's body is 0.66 m × 0.60 m; the wheels alone reach 0.30 m ahead of the centre).
  double half_length = 0.33, half_width = 0.30;
  double stop_margin = 0.05;  // m around the footprint: contact
  double slow_margin = 0.30;  // m around the footprint: slow
  double slow_factor = 0.4;
  double horizon_s = 0.5;  // time to contact kept: about the time the base needs to stop
  double min_scale = 0.1;  // below this the command stops
  void validate() const;   // throws std::invalid_argument
};

struct MonitorResult {
  enum class Action { kFree, kSlow, kStop };
  Twist2D command;  // what may be sent
  Action action = Action::kFree;
  double scale = 1;    // command = scale × the command given
  std::string reason;  // empty when free
};

// Signed distance from a point (base_link) to the footprint grown by `margin`: < 0 inside.
double footprint_distance(const CollisionMonitorParams& p, double margin, double x, double y);

MonitorResult monitor_command(const CollisionMonitorParams& params,
                              const std::vector<ObstaclePoint>& points, const Twist2D& command);

}  // namespace mavi::collision_monitor
