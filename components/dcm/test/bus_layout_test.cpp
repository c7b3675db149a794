#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "mavi/dcm/bus_layout.hpp"

namespace mavi::dcm {
namespace {

TEST(BusLayout, TheRobotsLayoutHasEverySensorOnceAndFifteenServos) {
  const BusLayout layout = load_bus_layout(std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml");
  EXPECT_EQ(layout.baud, 1'000'000u);
  EXPECT_NE(layout.source.find("robot_bus.yaml"), std::string::npos);
  for (const auto& role : sensor_roles()) {
    ASSERT_NE(layout.by_role(role), nullptr) << role;
    EXPECT_FALSE(layout.by_role(role)->is_servo());
  }
  std::size_t servos = 0;
  for (const auto& d : layout.devices) servos += d.is_servo();
  EXPECT_EQ(servos, 15u);  // four wheels, the lift, five arm joints, two grippers, the head's three
  EXPECT_EQ(layout.devices.size(), servos + sensor_roles().size());
  // Servo roles are joint names: that they are the robot description's is joint_limits_test's.
  EXPECT_TRUE(layout.by_role("shoulder")->is_servo());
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
  e = error_of("  - {id: 1, model: MAVI-US, role: left_wheel}\n");
  EXPECT_NE(e.find("unknown sensor role 'left_wheel'"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-106(2.0), role: body_imu, mode: velocity}\n");
  EXPECT_NE(e.find("role body_imu needs a MAVI-IMU"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-64, role: front_left_wheel, mode: velocity}\n");
  EXPECT_NE(e.find("unknown model 'MX-64'"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MAVI-US, role: body_imu}\n");
  EXPECT_NE(e.find("needs a MAVI-IMU"), std::string::npos) << e;
  // The limits are the robot description's: the layout refuses them, saying where they are.
  e = error_of(
      "  - {id: 1, model: MX-106(2.0), role: shoulder, mode: position, min: -1, max: 1}\n");
  EXPECT_NE(e.find(":3: unknown key 'min': a joint's limits are the robot description's"),
            std::string::npos)
      << e;
  e = error_of(
      "  - {id: 1, model: MX-106(2.0), role: shoulder, mode: position, max_velocity: 1}\n");
  EXPECT_NE(e.find("unknown key 'max_velocity'"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-106(2.0), role: shoulder, mode: turbo}\n");
  EXPECT_NE(e.find("mode 'turbo'"), std::string::npos) << e;
  e = error_of("  - {id: 300, model: MX-106(2.0), role: shoulder, mode: position}\n");
  EXPECT_NE(e.find("outside [0, 252]"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-106(2.0), role: \"\", mode: position}\n");
  EXPECT_NE(e.find("role is empty"), std::string::npos) << e;
  e = error_of(
      "  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: velocity, direction: 2}\n");
  EXPECT_NE(e.find("direction must be 1 or -1"), std::string::npos) << e;
  e = error_of("  - {id: 20, model: MAVI-IMU, role: body_imu, mode: velocity}\n");
  EXPECT_NE(e.find("is for servos"), std::string::npos) << e;
  e = error_of("  - {id: 11, model: MX-106(2.0), role: gripper, mode: position, max_current: 9}\n");
  EXPECT_NE(e.find("max_current must be in (0, 6.88] A"), std::string::npos) << e;
  EXPECT_THROW(load_bus_layout("/nonexistent/bus.yaml"), BusLayoutError);
}

TEST(BusLayout, TheWheelBaseIsNotTheLayoutsAnyMore) {
  const auto path =
      std::filesystem::temp_directory_path() / ("mavi_base_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << "baud: 1000000\nbase: {wheel_radius: 0.076, lx: 0.225, ly: 0.215}\n"
                         "devices: []\n";
  try {
    load_bus_layout(path.string());
    ADD_FAILURE() << "base: accepted";
  } catch (const BusLayoutError& e) {
    EXPECT_NE(std::string(e.what()).find(":2: unknown key 'base': the wheel base is the robot "
                                         "description's"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mavi::dcm
