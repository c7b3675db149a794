#include "mavi/geometry/quaternion.hpp"

#include <cmath>

#include "mavi/geometry/pose2d.hpp"

namespace mavi {

double yaw_from_quaternion(const Eigen::Quaterniond& q) {
  const double r10 = 2 * (q.w() * q.z() + q.x() * q.y());
  const double r00 = q.w() * q.w() + q.x() * q.x() - q.y() * q.y() - q.z() * q.z();
  return wrap_angle(std::atan2(r10, r00));
}

Eigen::Quaterniond quaternion_from_yaw(double yaw) {
  return {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
}

}  // namespace mavi
