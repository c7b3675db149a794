#include "mavi/geometry/msg_conversions.hpp"

#include "mavi/geometry/quaternion.hpp"

namespace mavi {

Eigen::Quaterniond quaternion_from_msg(const geometry_msgs::msg::Quaternion& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

geometry_msgs::msg::Quaternion to_quaternion_msg(const Eigen::Quaterniond& q) {
  geometry_msgs::msg::Quaternion m;
  m.w(q.w());
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  return m;
}

Pose2D pose2d_from_msg(const geometry_msgs::msg::Pose& p) {
  return {p.position().x(), p.position().y(),
          yaw_from_quaternion(quaternion_from_msg(p.orientation()))};
}

Pose2D pose2d_from_msg(const geometry_msgs::msg::Transform& t) {
  return {t.translation().x(), t.translation().y(),
          yaw_from_quaternion(quaternion_from_msg(t.rotation()))};
}

geometry_msgs::msg::Pose to_pose_msg(const Pose2D& p) {
  geometry_msgs::msg::Pose m;
  m.position().x(p.x);
  m.position().y(p.y);
  m.position().z(0);
  m.orientation(to_quaternion_msg(quaternion_from_yaw(p.yaw)));
  return m;
}

geometry_msgs::msg::Transform to_transform_msg(const Pose2D& p) {
  geometry_msgs::msg::Transform m;
  m.translation().x(p.x);
  m.translation().y(p.y);
  m.translation().z(0);
  m.rotation(to_quaternion_msg(quaternion_from_yaw(p.yaw)));
  return m;
}

Twist2D twist2d_from_msg(const geometry_msgs::msg::Twist& t) {
  return {t.linear().x(), t.linear().y(), t.angular().z()};
}

geometry_msgs::msg::Twist to_twist_msg(const Twist2D& t) {
  geometry_msgs::msg::Twist m;
  m.linear().x(t.vx);
  m.linear().y(t.vy);
  m.linear().z(0);
  m.angular().x(0);
  m.angular().y(0);
  m.angular().z(t.wz);
  return m;
}

}  // namespace mavi
