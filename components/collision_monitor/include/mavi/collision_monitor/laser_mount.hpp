#pragma once
// Where the laser looks from, in the plane of base_link: its pose in base_link
// (mavi::CollisionMonitor composes it out of tf_static, through whatever fixed frames lie between)
// reduced to x, y and yaw. Only a laser whose scan plane is base_link's may be reduced so: a tilted
// one scans the floor or over the obstacles, and one upside down (roll π) would be mirrored in the
// plane, its left seen as right, with nothing in its points to tell.
#include <optional>

#include <Eigen/Geometry>

namespace mavi::collision_monitor {

struct PlanarLaserMount {
  double x, y, yaw;  // m, m, rad in base_link
};

// The most a laser's z axis may lean from base_link's. Within it the beams are placed in the plane
// as if level: off by r·(1 − cos tilt), under 2 mm at the lidar's 12 m.
inline constexpr double kMaxLaserTilt = 0.0175;  // rad (1°)

// The angle between the laser's z axis and base_link's (rad, 0 level, π upside down): roll and
// pitch together.
double laser_tilt(const Eigen::Isometry3d& base_to_laser);

// The mount in the plane; nullopt when the laser is tilted past kMaxLaserTilt or the transform is
// not finite.
std::optional<PlanarLaserMount> planar_laser_mount(const Eigen::Isometry3d& base_to_laser);

}  // namespace mavi::collision_monitor
