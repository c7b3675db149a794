#include <gtest/gtest.h>

#include <fstream>

#include "mavi/manipulator/arm_description.hpp"

namespace mavi::manipulator {
namespace {

const std::string kFile = std::string(MAVI_SOURCE_DIR) + "/params/arm.yaml";

std::string error_of(const std::string& from, const std::string& to) {
  std::ifstream in(kFile);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = ::testing::TempDir() + "/arm_test.yaml";
  std::ofstream(path) << text;
  try {
    load_arm_description(path);
  } catch (const ArmDescriptionError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmDescription, TheShippedArmLoads) {
  const ArmDescription arm = load_arm_description(kFile);
  EXPECT_EQ(arm.joint_names[0], "lift");
  EXPECT_DOUBLE_EQ(arm.geometry.l1, 0.30);
  EXPECT_DOUBLE_EQ(arm.motion.max_velocity[0], 0.007);
  ASSERT_EQ(arm.grippers.size(), 2u);
  EXPECT_EQ(arm.grippers[1].role, "base_gripper");
  EXPECT_NEAR(arm.grippers[0].width(arm.grippers[0].open_position), 0.085, 1e-12);
  EXPECT_NEAR(arm.grippers[0].position(0.0), arm.grippers[0].closed_position, 1e-12);
}

TEST(ArmDescription, MistakesAreNamedWithTheirLine) {
  EXPECT_NE(error_of("l3: 0.10", "l33: 0.10").find("unknown key 'l33' in geometry"),
            std::string::npos);
  EXPECT_NE(
      error_of("lift_efficiency: 0.4", "lift_efficiency: 1.4").find("lift_efficiency must be <= 1"),
      std::string::npos);
  EXPECT_NE(error_of("l1: 0.30", "l1: .nan").find("geometry.l1 is not finite"), std::string::npos);
  EXPECT_NE(error_of("  lower: [0.0,", "  lower: [0.7,").find("joints.lower must be below"),
            std::string::npos);
  EXPECT_NE(
      error_of("max_velocity: [0.007,", "max_velocity: [0.007, 1.0,").find("must list 6 values"),
      std::string::npos);
  const std::string e = error_of("wrist_com_m: 0.09", "wrist_com: 0.09");
  EXPECT_NE(e.find("arm_test.yaml:"), std::string::npos) << e;
  EXPECT_THROW(load_arm_description("/nonexistent/arm.yaml"), ArmDescriptionError);
}

}  // namespace
}  // namespace mavi::manipulator
