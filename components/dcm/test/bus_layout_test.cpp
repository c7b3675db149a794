#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "mavi/dcm/bus_layout.hpp"

namespace mavi::dcm {
namespace {

TEST(BusLayout, TheRobotsLayoutHasEveryRoleOnce) {
  const BusLayout layout = load_bus_layout(std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml");
  EXPECT_EQ(layout.baud, 1'000'000u);
  for (const auto& role : servo_roles()) {
    const DeviceSpec* d = layout.by_role(role);
    ASSERT_NE(d, nullptr) << role;
    EXPECT_TRUE(d->is_servo());
  }
  for (const auto& role : sensor_roles()) {
    ASSERT_NE(layout.by_role(role), nullptr) << role;
    EXPECT_FALSE(layout.by_role(role)->is_servo());
  }
  EXPECT_EQ(layout.devices.size(), servo_roles().size() + sensor_roles().size());
  EXPECT_EQ(layout.by_role("front_right_wheel")->direction, -1);
  EXPECT_TRUE(layout.by_role("lift")->is_linear());
  EXPECT_EQ(layout.by_id(20)->model, &imu_module());
}

class BadLayout : public ::testing::Test {
 protected:
  std::string error_of(const std::string& devices) {
    const auto path =
        std::filesystem::temp_directory_path() / ("mavi_bus_" + std::to_string(getpid()) + ".yaml");
    std::ofstream(path) << "baud: 1000000\ndevices:\n" << devices;
    try {
      load_bus_layout(path.string());
    } catch (const BusLayoutError& e) {
      std::filesystem::remove(path);
      return e.what();
    }
    std::filesystem::remove(path);
    return "";
  }
};

TEST_F(BadLayout, ErrorsNameTheLineAndTheProblem) {
  const std::string wheel =
      "  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: velocity}\n";
  EXPECT_EQ(error_of(wheel), "");
  std::string e =
      error_of(wheel + "  - {id: 1, model: MX-106(2.0), role: rear_left_wheel, mode: velocity}\n");
  EXPECT_NE(e.find(":4: ID 1 is used twice"), std::string::npos) << e;
  e = error_of(wheel + "  - {id: 2, model: MX-106(2.0), role: front_left_wheel, mode: velocity}\n");
  EXPECT_NE(e.find("role front_left_wheel is used twice"), std::string::npos) << e;
  e = error_of(
      "  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: velocity, directon: -1}\n");
  EXPECT_NE(e.find("unknown key 'directon'"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-106(2.0), role: left_wheel, mode: velocity}\n");
  EXPECT_NE(e.find("unknown role 'left_wheel'"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-64, role: front_left_wheel, mode: velocity}\n");
  EXPECT_NE(e.find("unknown model 'MX-64'"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MAVI-US, role: body_imu}\n");
  EXPECT_NE(e.find("needs a MAVI-IMU"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-106(2.0), role: shoulder, mode: position}\n");
  EXPECT_NE(e.find("needs min and max"), std::string::npos) << e;
  e = error_of(
      "  - {id: 1, model: MX-106(2.0), role: shoulder, mode: position, min: 1, max: -1}\n");
  EXPECT_NE(e.find("min must be below max"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-106(2.0), role: shoulder, mode: turbo, min: -1, max: 1}\n");
  EXPECT_NE(e.find("mode 'turbo'"), std::string::npos) << e;
  e = error_of(
      "  - {id: 300, model: MX-106(2.0), role: shoulder, mode: position, min: -1, max: 1}\n");
  EXPECT_NE(e.find("outside [0, 252]"), std::string::npos) << e;
  e = error_of(
      "  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: velocity, direction: 2}\n");
  EXPECT_NE(e.find("direction must be 1 or -1"), std::string::npos) << e;
  e = error_of("  - {id: 20, model: MAVI-IMU, role: body_imu, mode: velocity}\n");
  EXPECT_NE(e.find("is for servos"), std::string::npos) << e;
  e = error_of(
      "  - {id: 5, model: MX-106(2.0), role: lift, mode: extended_position, lead_m_per_rev: 0.008, "
      "min: 0, max: 0.6, "
      "max_velocity: 0.05}\n");
  EXPECT_NE(e.find("beyond the MX-106's"), std::string::npos) << e;  // 39 rad/s at the motor
  EXPECT_THROW(load_bus_layout("/nonexistent/bus.yaml"), BusLayoutError);
}

}  // namespace
}  // namespace mavi::dcm
