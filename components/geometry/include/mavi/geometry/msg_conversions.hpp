#pragma once
// The planar pose and twist, and Eigen's quaternion, to and from the geometry_msgs types.
//
// Planar: a pose or transform from a message keeps x, y and the yaw of its rotation
// (yaw_from_quaternion); z, roll and pitch are dropped. One into a message has z = 0 and the
// rotation by yaw about z. A twist keeps linear x, y and angular z; into a message the rest is 0.
// Quaternions are copied component by component, not normalized: a caller that must refuse a
// quaternion far from unit length (a typo, not rounding) still sees it.
#include <Eigen/Geometry>

#include "geometry_msgs/msg/Pose.h"
#include "geometry_msgs/msg/Quaternion.h"
#include "geometry_msgs/msg/Transform.h"
#include "geometry_msgs/msg/Twist.h"
#include "mavi/geometry/pose2d.hpp"

namespace mavi {

Eigen::Quaterniond quaternion_from_msg(const geometry_msgs::msg::Quaternion& q);
geometry_msgs::msg::Quaternion to_quaternion_msg(const Eigen::Quaterniond& q);

Pose2D pose2d_from_msg(const geometry_msgs::msg::Pose& p);
Pose2D pose2d_from_msg(const geometry_msgs::msg::Transform& t);
geometry_msgs::msg::Pose to_pose_msg(const Pose2D& p);
geometry_msgs::msg::Transform to_transform_msg(const Pose2D& p);

Twist2D twist2d_from_msg(const geometry_msgs::msg::Twist& t);
geometry_msgs::msg::Twist to_twist_msg(const Twist2D& t);

}  // namespace mavi
