#include "mavi/collision_monitor/laser_mount.hpp"

#include <cmath>

namespace mavi::collision_monitor {

double laser_tilt(const Eigen::Isometry3d& base_to_laser) {
  // The laser's z axis in base_link is the rotation's third column; atan2 keeps small angles
  // exact where acos of its z would lose them.
  const Eigen::Vector3d z = base_to_laser.linear().col(2);
  return std::atan2(std::hypot(z.x(), z.y()), z.z());
}

std::optional<PlanarLaserMount> planar_laser_mount(const Eigen::Isometry3d& base_to_laser) {
  const double tilt = laser_tilt(base_to_laser);
  if (!(tilt <= kMaxLaserTilt)) return std::nullopt;  // NaN fails too
  const Eigen::Matrix3d r = base_to_laser.linear();
  const PlanarLaserMount mount{base_to_laser.translation().x(), base_to_laser.translation().y(),
                               std::atan2(r(1, 0), r(0, 0))};
  if (!std::isfinite(mount.x) || !std::isfinite(mount.y) || !std::isfinite(mount.yaw))
    return std::nullopt;
  return mount;
}

}  // namespace mavi::collision_monitor
