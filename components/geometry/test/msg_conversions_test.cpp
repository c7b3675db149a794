#include "mavi/geometry/msg_conversions.hpp"

#include <gtest/gtest.h>

#include "mavi/geometry/quaternion.hpp"

namespace mavi {
namespace {

TEST(MsgConversions, QuaternionRoundTripsComponentByComponent) {
  const Eigen::Quaterniond q(0.1, -0.2, 0.3, 0.9);  // (w, x, y, z); not unit, and kept so
  const geometry_msgs::msg::Quaternion m = to_quaternion_msg(q);
  EXPECT_EQ(m.w(), 0.1);
  EXPECT_EQ(m.x(), -0.2);
  EXPECT_EQ(m.y(), 0.3);
  EXPECT_EQ(m.z(), 0.9);
  EXPECT_EQ(quaternion_from_msg(m).coeffs(), q.coeffs());
}

TEST(MsgConversions, PoseRoundTripsThroughPoseAndTransform) {
  for (const Pose2D p : {Pose2D{1.5, -2.25, 0.75}, Pose2D{0, 0, M_PI}, Pose2D{-3, 4, -2.0}}) {
    const geometry_msgs::msg::Pose m = to_pose_msg(p);
    EXPECT_EQ(m.position().x(), p.x);
    EXPECT_EQ(m.position().y(), p.y);
    EXPECT_EQ(m.position().z(), 0.0);
    EXPECT_NEAR(m.orientation().w(), std::cos(p.yaw / 2), 1e-15);
    EXPECT_NEAR(m.orientation().z(), std::sin(p.yaw / 2), 1e-15);
    EXPECT_EQ(m.orientation().x(), 0.0);
    EXPECT_EQ(m.orientation().y(), 0.0);
    const Pose2D back = pose2d_from_msg(m);
    EXPECT_EQ(back.x, p.x);
    EXPECT_EQ(back.y, p.y);
    EXPECT_NEAR(back.yaw, p.yaw, 1e-12);

    const geometry_msgs::msg::Transform t = to_transform_msg(p);
    EXPECT_EQ(t.translation().x(), p.x);
    EXPECT_EQ(t.translation().y(), p.y);
    EXPECT_EQ(t.translation().z(), 0.0);
    EXPECT_EQ(t.rotation().w(), m.orientation().w());
    EXPECT_EQ(t.rotation().z(), m.orientation().z());
    const Pose2D from_t = pose2d_from_msg(t);
    EXPECT_EQ(from_t.x, p.x);
    EXPECT_EQ(from_t.y, p.y);
    EXPECT_NEAR(from_t.yaw, p.yaw, 1e-12);
  }
}

TEST(MsgConversions, APoseFromAMessageIsItsShadowOnTheFloor) {
  // Height, roll and pitch are dropped; the heading of the x axis is kept.
  geometry_msgs::msg::Pose m;
  m.position().x(1);
  m.position().y(2);
  m.position().z(0.8);
  const Eigen::Quaterniond q = quaternion_from_yaw(-1.0) *
                               Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX());
  m.orientation(to_quaternion_msg(q));
  const Pose2D p = pose2d_from_msg(m);
  EXPECT_EQ(p.x, 1.0);
  EXPECT_EQ(p.y, 2.0);
  EXPECT_NEAR(p.yaw, -1.0, 1e-12);
}

TEST(MsgConversions, TwistRoundTripsAndKeepsThePlanarPartOnly) {
  const Twist2D t{0.4, -0.1, 1.25};
  const geometry_msgs::msg::Twist m = to_twist_msg(t);
  EXPECT_EQ(m.linear().x(), 0.4);
  EXPECT_EQ(m.linear().y(), -0.1);
  EXPECT_EQ(m.linear().z(), 0.0);
  EXPECT_EQ(m.angular().x(), 0.0);
  EXPECT_EQ(m.angular().y(), 0.0);
  EXPECT_EQ(m.angular().z(), 1.25);
  EXPECT_EQ(twist2d_from_msg(m), t);

  geometry_msgs::msg::Twist full = m;
  full.linear().z(3);
  full.angular().x(2);
  full.angular().y(1);
  EXPECT_EQ(twist2d_from_msg(full), t);
}

}  // namespace
}  // namespace mavi
