#include <gtest/gtest.h>

#include "mavi/dcm/servo_info.hpp"

namespace mavi::dcm {
namespace {

const std::string kLayout = std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml";

TEST(ServoInfo, TellsAControllerWhatItsServosAreWithoutTheLayout) {
  const auto lift = servo_info(kLayout, "lift");
  ASSERT_TRUE(lift);
  EXPECT_TRUE(lift->current_based_position);
  EXPECT_DOUBLE_EQ(lift->max_current_a, 4.0);
  EXPECT_DOUBLE_EQ(lift->lead_m_per_rev, 0.008);
  const auto gripper = servo_info(kLayout, "gripper");
  ASSERT_TRUE(gripper);
  EXPECT_DOUBLE_EQ(gripper->max_current_a, 2.0);
  EXPECT_DOUBLE_EQ(gripper->lead_m_per_rev, 0.0);
  EXPECT_FALSE(servo_info(kLayout, "ptru_pan")->current_based_position);
  EXPECT_FALSE(servo_info(kLayout, "body_imu"));  // a sensor, not a servo
  EXPECT_FALSE(servo_info(kLayout, "tail"));
  EXPECT_THROW(servo_info("/nonexistent/bus.yaml", "lift"), std::runtime_error);
}

}  // namespace
}  // namespace mavi::dcm
