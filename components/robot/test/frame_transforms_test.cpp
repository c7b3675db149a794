#include "mavi/robot/frame_transforms.hpp"

#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

namespace mavi::robot {
namespace {

const RobotDescription& mavi() {
  static const RobotDescription d = RobotDescription::load(MAVI_ROBOT_URDF);
  return d;
}

TEST(FrameTransforms, EveryFixedJointOnceAndNoMovableOne) {
  const auto fixed = fixed_frame_transforms(mavi());
  std::set<std::string> children;
  for (const auto& f : fixed) {
    EXPECT_TRUE(children.insert(f.child).second) << f.child << " twice";
    const Joint& j = mavi().joint(mavi().chain(f.child).back()->name);
    EXPECT_FALSE(j.movable()) << f.child;
    EXPECT_EQ(f.parent, j.parent);
    EXPECT_TRUE(f.transform.isApprox(j.origin, 1e-15));
  }
  std::size_t expected = 0;
  for (const Joint& j : mavi().joints()) expected += j.movable() ? 0 : 1;
  EXPECT_EQ(fixed.size(), expected);
  for (const char* frame :
       {"laser", "body_imu_link", "ultrasonic_0", "ultrasonic_11", "arm_base_link", "tool_link",
        "head_imu_link", "stereo_left_optical", "stereo_right_optical"})
    EXPECT_TRUE(children.count(frame)) << frame;
  EXPECT_FALSE(children.count("head_link")) << "behind a movable joint";
}

TEST(FrameTransforms, AJointStateGivesTheJointsItNamesAtTheirPositions) {
  const auto moved =
      joint_state_transforms(mavi(), {"ptru_pan", "lift", "front_left_wheel"}, {0.5, 0.2, 3.0});
  ASSERT_EQ(moved.transforms.size(), 3u);
  EXPECT_EQ(moved.non_finite + moved.unknown, 0u);
  EXPECT_FALSE(moved.invalid);
  EXPECT_EQ(moved.transforms[0].parent, "base_link");
  EXPECT_EQ(moved.transforms[0].child, "ptru_pan_link");
  EXPECT_TRUE(moved.transforms[0].transform.isApprox(mavi().joint("ptru_pan").transform(0.5)));
  EXPECT_EQ(moved.transforms[1].child, "lift_link");
  EXPECT_NEAR(moved.transforms[1].transform.translation().z(), 0.2, 1e-12);
  EXPECT_EQ(moved.transforms[2].child, "front_left_wheel_link");
}

TEST(FrameTransforms, NonFinitePositionsAreSkippedAndUnknownNamesIgnored) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto moved = joint_state_transforms(
      mavi(), {"shoulder", "elbow", "wrist_yaw", "no_such_joint", "laser_joint"},
      {nan, inf, 0.1, 0.0, 0.0});
  ASSERT_EQ(moved.transforms.size(), 1u);
  EXPECT_EQ(moved.transforms[0].child, "wrist_yaw_link");
  EXPECT_EQ(moved.non_finite, 2u);
  EXPECT_EQ(moved.unknown, 2u) << "an unknown name, and a fixed joint (tf_static has it)";
}

TEST(FrameTransforms, NamesAndPositionsOfDifferentLengthsAreIgnoredWhole) {
  const auto moved = joint_state_transforms(mavi(), {"shoulder", "elbow"}, {0.1});
  EXPECT_TRUE(moved.invalid);
  EXPECT_TRUE(moved.transforms.empty());
}

}  // namespace
}  // namespace mavi::robot
