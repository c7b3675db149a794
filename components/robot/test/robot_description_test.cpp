#include "mavi/robot/robot_description.hpp"

#include <cmath>
#include <regex>
#include <string>

#include <gtest/gtest.h>

namespace mavi::robot {
namespace {

const RobotDescription& mavi() {
  static const RobotDescription d = RobotDescription::load(MAVI_ROBOT_URDF);
  return d;
}

// The description with one text replaced (a test of what the loader derives or refuses).
RobotDescription edited(const std::string& from, const std::string& to) {
  std::string text = mavi().urdf_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return RobotDescription::parse(text, "edited.urdf");
}

TEST(RobotDescription, GivesTheWheelBaseFromTheWheelsJointsAndCylinders) {
  const WheelBase& w = mavi().wheel_base();
  EXPECT_DOUBLE_EQ(w.wheel_radius, 0.076);
  EXPECT_DOUBLE_EQ(w.lx, 0.225);
  EXPECT_DOUBLE_EQ(w.ly, 0.215);
  EXPECT_EQ(w.joints[0], "front_left_wheel");
  EXPECT_EQ(w.joints[1], "front_right_wheel");
  EXPECT_EQ(w.joints[2], "rear_left_wheel");
  EXPECT_EQ(w.joints[3], "rear_right_wheel");
  EXPECT_DOUBLE_EQ(w.max_wheel_velocity, 5.0);
}

TEST(RobotDescription, TheFootprintIsTheBaseCollisionBox) {
  EXPECT_DOUBLE_EQ(mavi().footprint().half_length, 0.33);
  EXPECT_DOUBLE_EQ(mavi().footprint().half_width, 0.30);
}

TEST(RobotDescription, GivesJointLimitsAndRefusesAJointItDoesNotHave) {
  const auto [lo, hi] = mavi().position_limits("lift");
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 0.60);
  EXPECT_DOUBLE_EQ(mavi().joint("shoulder").velocity, 2.0);
  EXPECT_THROW(mavi().position_limits("front_left_wheel"), RobotDescriptionError);
  try {
    mavi().joint("sholder");
    FAIL();
  } catch (const RobotDescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("sholder"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mavi.urdf"), std::string::npos);
  }
}

TEST(RobotDescription, GivesTwelveUltrasonicMountsEveryThirtyDegrees) {
  const auto mounts = mavi().numbered_mounts("ultrasonic_");
  ASSERT_EQ(mounts.size(), 12u);
  for (std::size_t n = 0; n < 12; ++n) {
    const double a = static_cast<double>(n) * M_PI / 6;
    EXPECT_NEAR(mounts[n].x, 0.30 * std::cos(a), 1e-6) << n;
    EXPECT_NEAR(mounts[n].y, 0.30 * std::sin(a), 1e-6) << n;
    EXPECT_NEAR(std::remainder(mounts[n].yaw - a, 2 * M_PI), 0, 1e-6) << n;
  }
}

TEST(RobotDescription, AMountThroughAMovingJointIsRefusedButTransformFollowsTheJoints) {
  EXPECT_THROW(mavi().fixed_transform("stereo_left_optical"), RobotDescriptionError);
  const auto at = [](double pan) {
    return mavi().transform("stereo_left",
                            [pan](const std::string& j) { return j == "ptru_pan" ? pan : 0.0; });
  };
  // The left camera sits 0.03 m to the head's left: pan a quarter turn and it is behind the axis.
  EXPECT_NEAR(at(0).translation().y() - at(M_PI / 2).translation().y(), 0.03, 1e-9);
  EXPECT_NEAR(at(M_PI / 2).translation().x(), 0.05 - 0.03, 1e-9);
  // An optical frame looks along the head's x: its z axis is base_link's x at zero pan.
  const Eigen::Isometry3d optical =
      mavi().transform("stereo_left_optical", [](const std::string&) { return 0.0; });
  EXPECT_TRUE(optical.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-9));
  EXPECT_TRUE(optical.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));
}

TEST(RobotDescription, ChangingTheWheelCylinderChangesTheRadiusAndAnUnequalWheelIsRefused) {
  std::string text = mavi().urdf_text();
  text =
      std::regex_replace(text, std::regex("cylinder radius=\"0.076\""), "cylinder radius=\"0.1\"");
  EXPECT_DOUBLE_EQ(RobotDescription::parse(text, "big.urdf").wheel_base().wheel_radius, 0.1);
  EXPECT_THROW(edited("cylinder radius=\"0.076\"", "cylinder radius=\"0.08\""),
               RobotDescriptionError);
  EXPECT_THROW(edited("origin xyz=\"0.225 0.215 0.076\"", "origin xyz=\"0.2 0.215 0.076\""),
               RobotDescriptionError);
}

TEST(RobotDescription, AWheelThatRollsBackwardOrHasNoVelocityLimitIsRefused) {
  // The front-left wheel's axis turned to -y: a positive velocity would roll it backward.
  EXPECT_THROW(edited("<origin xyz=\"0.225 0.215 0.076\"/><axis xyz=\"0 1 0\"/>",
                      "<origin xyz=\"0.225 0.215 0.076\"/><axis xyz=\"0 -1 0\"/>"),
               RobotDescriptionError);
  // The same axle written as x in a joint frame turned a quarter about z is fine.
  EXPECT_NO_THROW(edited("<origin xyz=\"0.225 0.215 0.076\"/><axis xyz=\"0 1 0\"/>",
                         "<origin xyz=\"0.225 0.215 0.076\" rpy=\"0 0 1.5707963267948966\"/>"
                         "<axis xyz=\"1 0 0\"/>"));
  try {
    std::string text = mavi().urdf_text();
    const std::string limit = "<limit velocity=\"5.0\" effort=\"8.0\"/>";
    text.replace(text.find(limit), limit.size(), "");
    RobotDescription::parse(text, "no_limit.urdf");
    FAIL() << "a wheel without a velocity limit was taken";
  } catch (const RobotDescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("front_left_wheel"), std::string::npos) << e.what();
  }
}

TEST(RobotDescription, ABrokenFileIsAnErrorNamingIt) {
  EXPECT_THROW(RobotDescription::parse("<robot name=\"x\"><link", "broken.urdf"),
               RobotDescriptionError);
  EXPECT_THROW(RobotDescription::load("/nonexistent/mavi.urdf"), RobotDescriptionError);
  EXPECT_THROW(edited("<link name=\"base_link\">", "<link name=\"chassis\">"),
               RobotDescriptionError);
}

}  // namespace
}  // namespace mavi::robot
