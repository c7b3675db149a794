#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "mavi/manipulator/arm_description.hpp"
#include "mavi/robot/robot_description.hpp"

namespace mavi::manipulator {
namespace {

const std::string kFile = std::string(MAVI_SOURCE_DIR) + "/params/arm.yaml";

const robot::RobotDescription& mavi() {
  static const robot::RobotDescription d =
      robot::RobotDescription::load(std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf");
  return d;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The shipped URDF with one piece of text replaced.
robot::RobotDescription urdf_with(const std::string& from, const std::string& to) {
  return robot::RobotDescription::parse(replaced(mavi().urdf_text(), from, to), "edited.urdf");
}

// The error of loading the shipped arm.yaml with one piece of text replaced.
std::string error_of(const std::string& from, const std::string& to,
                     const robot::RobotDescription& robot = mavi()) {
  std::ifstream in(kFile);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = ::testing::TempDir() + "/arm_test.yaml";
  std::ofstream(path) << replaced(text, from, to);
  try {
    load_arm_description(path, robot);
  } catch (const ArmDescriptionError& e) {
    return e.what();
  }
  return "";
}

std::string urdf_error(const std::string& from, const std::string& to) {
  try {
    load_arm_description(kFile, urdf_with(from, to));
  } catch (const ArmDescriptionError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmDescription, TheShippedArmTakesItsGeometryFromTheUrdf) {
  const ArmDescription arm = load_arm_description(kFile, mavi());
  const std::array<std::string, 6> names{"lift",      "shoulder",    "elbow",
                                         "wrist_yaw", "wrist_pitch", "wrist_roll"};
  EXPECT_EQ(arm.joint_names, names);
  // The figures params/arm.yaml held before they moved to mavi.urdf.
  EXPECT_DOUBLE_EQ(arm.mount.x, 0.12);
  EXPECT_DOUBLE_EQ(arm.mount.y, 0.0);
  EXPECT_DOUBLE_EQ(arm.mount.z, 0.10);
  EXPECT_DOUBLE_EQ(arm.mount.yaw, 0.0);
  const double lengths[6] = {arm.geometry.l0, arm.geometry.l1, arm.geometry.l2,
                             arm.geometry.l3, arm.geometry.l4, arm.geometry.l5};
  const double expected[6] = {0.45, 0.30, 0.25, 0.10, 0.10, 0.12};
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(lengths[i], expected[i]) << "l" << i;
  EXPECT_EQ(arm.limits.lower, (JointVector{0.0, -2.5, -2.6, -2.6, -1.6, -3.1}));
  EXPECT_EQ(arm.limits.upper, (JointVector{0.6, 2.5, 2.6, 2.6, 1.6, 3.1}));
  EXPECT_DOUBLE_EQ(arm.motion.max_velocity[0], 0.007);
  ASSERT_EQ(arm.grippers.size(), 2u);
  EXPECT_EQ(arm.grippers[1].role, "base_gripper");
  EXPECT_DOUBLE_EQ(arm.grippers[0].open_position, 0.0);
  EXPECT_DOUBLE_EQ(arm.grippers[0].closed_position, 1.2);
  EXPECT_NEAR(arm.grippers[0].width(arm.grippers[0].open_position), 0.085, 1e-12);
  EXPECT_NEAR(arm.grippers[0].position(0.0), arm.grippers[0].closed_position, 1e-12);
}

TEST(ArmDescription, AnotherUrdfIsAnotherArm) {
  const ArmDescription longer =
      load_arm_description(kFile, urdf_with("<origin xyz=\"0.30 0 0\"/><axis xyz=\"0 0 1\"/>",
                                            "<origin xyz=\"0.35 0 0\"/><axis xyz=\"0 0 1\"/>"));
  EXPECT_DOUBLE_EQ(longer.geometry.l1, 0.35);
  const ArmDescription turned = load_arm_description(
      kFile, urdf_with("<child link=\"arm_base_link\"/><origin xyz=\"0.12 0 0.10\"/>",
                       "<child link=\"arm_base_link\"/><origin xyz=\"0.12 0.05 0.10\" "
                       "rpy=\"0 0 0.5\"/>"));
  EXPECT_DOUBLE_EQ(turned.mount.y, 0.05);
  EXPECT_NEAR(turned.mount.yaw, 0.5, 1e-12);
  const ArmDescription narrow = load_arm_description(
      kFile,
      urdf_with("<limit lower=\"-1.6\" upper=\"1.6\"", "<limit lower=\"-1.2\" upper=\"1.4\""));
  EXPECT_DOUBLE_EQ(narrow.limits.lower[4], -1.2);
  EXPECT_DOUBLE_EQ(narrow.limits.upper[4], 1.4);
  // A gripper closed at its lower limit opens at its upper.
  std::string e = error_of("gripper: {closed_at: upper", "gripper: {closed_at: lower");
  EXPECT_EQ(e, "");
}

TEST(ArmDescription, AChainThatIsNotTheCylindricalArmIsNamedByItsJoint) {
  std::string e = urdf_error("<origin xyz=\"0.10 0 0\"/><axis xyz=\"0 -1 0\"/>",
                             "<origin xyz=\"0.10 0 0\"/><axis xyz=\"0 1 0\"/>");
  EXPECT_NE(
      e.find("edited.urdf: joint 'wrist_pitch' (θ4 (wrist pitch)): its axis must be (0 -1 0)"),
      std::string::npos)
      << e;
  e = urdf_error("<origin xyz=\"0.30 0 0\"/><axis xyz=\"0 0 1\"/>",
                 "<origin xyz=\"0.30 0.02 0\"/><axis xyz=\"0 0 1\"/>");
  EXPECT_NE(e.find("joint 'elbow'"), std::string::npos) << e;
  EXPECT_NE(e.find("must lie on its parent's x axis"), std::string::npos) << e;
  e = urdf_error("<origin xyz=\"0.25 0 0\"/><axis xyz=\"0 0 1\"/>",
                 "<origin xyz=\"0.25 0 0\" rpy=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/>");
  EXPECT_NE(e.find("joint 'wrist_yaw'"), std::string::npos) << e;
  EXPECT_NE(e.find("origin is rotated"), std::string::npos) << e;
  e = urdf_error("<joint name=\"lift\" type=\"prismatic\">",
                 "<joint name=\"lift\" type=\"revolute\">");
  EXPECT_NE(e.find("joint 'lift' (the lift): must be prismatic, not revolute"), std::string::npos)
      << e;
  e = urdf_error("<child link=\"arm_base_link\"/><origin xyz=\"0.12 0 0.10\"/>",
                 "<child link=\"arm_base_link\"/><origin xyz=\"0.12 0 0.10\" rpy=\"0.2 0 0\"/>");
  EXPECT_NE(e.find("joint 'arm_mount' (the arm's mount): it is tilted"), std::string::npos) << e;
  e = urdf_error("<parent link=\"wrist_roll_link\"/><child link=\"tool_link\"/>",
                 "<parent link=\"wrist_pitch_link\"/><child link=\"tool_link\"/>");
  EXPECT_NE(e.find("the chain from base_link to tool_link is arm_mount, lift, shoulder, elbow, "
                   "wrist_yaw, wrist_pitch, tool_joint"),
            std::string::npos)
      << e;
  try {
    load_arm_description(kFile,
                         robot::RobotDescription::parse(
                             replaced(replaced(mavi().urdf_text(), "<link name=\"tool_link\"/>",
                                               "<link name=\"tool\"/>"),
                                      "<child link=\"tool_link\"/>", "<child link=\"tool\"/>"),
                             "toolless.urdf"));
    ADD_FAILURE() << "no error without a tool_link";
  } catch (const ArmDescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("toolless.urdf: no frame 'tool_link'"), std::string::npos)
        << e.what();
  }
}

TEST(ArmDescription, MistakesInArmYamlAreNamedWithTheirLine) {
  EXPECT_NE(error_of("wrist_com_m: 0.09", "wrist_com: 0.09").find("unknown key 'wrist_com'"),
            std::string::npos);
  EXPECT_NE(
      error_of("lift_efficiency: 0.4", "lift_efficiency: 1.4").find("lift_efficiency must be <= 1"),
      std::string::npos);
  EXPECT_NE(
      error_of("max_velocity: [0.007,", "max_velocity: [0.007, 1.0,").find("must list 6 values"),
      std::string::npos);
  // Geometry in arm.yaml is an unknown key: it is the URDF's.
  EXPECT_NE(error_of("joints:", "geometry: {l0: 0.45}\njoints:").find("unknown key 'geometry'"),
            std::string::npos);
  // Faster than the joint may go (the lift: 0.007 m/s in mavi.urdf).
  std::string e = error_of("max_velocity: [0.007,", "max_velocity: [0.01,");
  EXPECT_NE(e.find("joints.max_velocity 0.01 for lift is beyond its limit 0.007 in"),
            std::string::npos)
      << e;
  e = error_of("gripper: {closed_at: upper", "gripper: {closed_at: top");
  EXPECT_NE(e.find("closed_at is 'top' (allowed: lower, upper"), std::string::npos) << e;
  e = error_of("base_gripper: {", "claw: {");
  EXPECT_NE(e.find("gripper 'claw' is not a revolute joint with limits in"), std::string::npos)
      << e;
  e = error_of("wrist_com_m: 0.09", "wrist_com: 0.09");
  EXPECT_NE(e.find("arm_test.yaml:"), std::string::npos) << e;
  EXPECT_THROW(load_arm_description("/nonexistent/arm.yaml", mavi()), ArmDescriptionError);
}

}  // namespace
}  // namespace mavi::manipulator
