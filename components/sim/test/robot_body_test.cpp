// The simulated body from the robot description: MAVI's as the URDF has it, and the descriptions
// the simulation cannot represent refused with the frame or joint named.
#include <gtest/gtest.h>

#include <cmath>

#include "mavi/sim/robot_body.hpp"

namespace mavi::sim {
namespace {

const robot::RobotDescription& mavi() {
  static const robot::RobotDescription d =
      robot::RobotDescription::load(std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf");
  return d;
}

std::string error_with(const std::string& from, const std::string& to) {
  std::string text = mavi().urdf_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return "";
  text.replace(at, from.size(), to);
  try {
    robot_body(robot::RobotDescription::parse(text, "edited.urdf"));
  } catch (const robot::RobotDescriptionError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotBody, MavisBodyIsTheUrdfs) {
  const RobotBody b = robot_body(mavi());
  // The figures the simulator's parameters and the bus layout held before they moved to the URDF.
  EXPECT_DOUBLE_EQ(b.wheels.wheel_radius, 0.076);
  EXPECT_DOUBLE_EQ(b.wheels.lx, 0.225);
  EXPECT_DOUBLE_EQ(b.wheels.ly, 0.215);
  EXPECT_EQ(b.wheels.joints[1], "front_right_wheel");
  EXPECT_DOUBLE_EQ(b.footprint.half_length, 0.33);
  EXPECT_DOUBLE_EQ(b.footprint.half_width, 0.30);
  EXPECT_DOUBLE_EQ(b.lidar.x, 0.15);
  EXPECT_DOUBLE_EQ(b.lidar.y, 0.0);
  EXPECT_DOUBLE_EQ(b.lidar.yaw, 0.0);
  ASSERT_EQ(b.ultrasonics.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const double heading = static_cast<double>(i) * M_PI / 6;  // every 30°, 0.30 m out
    EXPECT_NEAR(b.ultrasonics[i].x, 0.30 * std::cos(heading), 1e-6) << i;
    EXPECT_NEAR(b.ultrasonics[i].y, 0.30 * std::sin(heading), 1e-6) << i;
    EXPECT_NEAR(std::remainder(b.ultrasonics[i].yaw - heading, 2 * M_PI), 0.0, 1e-6) << i;
    EXPECT_EQ(b.ultrasonics[i].frame, "ultrasonic_" + std::to_string(i));
  }
  EXPECT_EQ(b.head_joints, (std::array<std::string, 3>{"ptru_pan", "ptru_tilt", "ptru_roll"}));
  EXPECT_DOUBLE_EQ(b.head_offset[0], 0.05);
  EXPECT_DOUBLE_EQ(b.head_offset[1], 0.0);
  EXPECT_DOUBLE_EQ(b.head_offset[2], 1.30);
  EXPECT_DOUBLE_EQ(b.baseline, 0.06);
  EXPECT_DOUBLE_EQ(b.body_imu_x, 0.0);
  EXPECT_DOUBLE_EQ(b.body_imu_y, 0.0);
}

TEST(RobotBody, WhatTheSimulationCannotRepresentIsNamed) {
  std::string e = error_with(
      "<parent link=\"head_link\"/><child link=\"stereo_right\"/><origin xyz=\"0 -0.03 0\"/>",
      "<parent link=\"head_link\"/><child link=\"stereo_right\"/><origin xyz=\"0 -0.04 0\"/>");
  EXPECT_NE(e.find("edited.urdf: the simulated body: stereo_left and stereo_right"),
            std::string::npos)
      << e;
  e = error_with(
      "<parent link=\"ptru_pan_link\"/><child link=\"ptru_tilt_link\"/>",
      "<parent link=\"ptru_pan_link\"/><child link=\"ptru_tilt_link\"/><origin xyz=\"0 0 0.1\"/>");
  EXPECT_NE(e.find("joint 'ptru_tilt'"), std::string::npos) << e;
  e = error_with(
      "<parent link=\"ptru_tilt_link\"/><child link=\"head_link\"/>\n    <axis xyz=\"1 0 0\"/>",
      "<parent link=\"ptru_tilt_link\"/><child link=\"head_link\"/>\n    <axis xyz=\"0 0 1\"/>");
  EXPECT_NE(e.find("joint 'ptru_roll' must be the head's roll about x"), std::string::npos) << e;
  e = error_with("<child link=\"body_imu_link\"/><origin xyz=\"0 0 0.15\"/>",
                 "<child link=\"body_imu_link\"/><origin xyz=\"0 0 0.15\" rpy=\"0 0 1\"/>");
  EXPECT_NE(e.find("frame 'body_imu_link' must be unrotated"), std::string::npos) << e;
  e = error_with("<child link=\"head_imu_link\"/><origin xyz=\"-0.03 0 0.04\"/>",
                 "<child link=\"head_imu_link\"/><origin xyz=\"-0.03 0 0.04\" rpy=\"0.5 0 0\"/>");
  EXPECT_NE(e.find("frame 'head_imu_link' must be unrotated on head_link"), std::string::npos) << e;
}

}  // namespace
}  // namespace mavi::sim
