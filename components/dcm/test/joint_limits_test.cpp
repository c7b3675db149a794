#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include "mavi/dcm/joint_limits.hpp"
#include "mavi/robot/robot_description.hpp"

namespace mavi::dcm {
namespace {

const std::string kLayout = std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml";
const std::string kUrdf = std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf";

const robot::RobotDescription& mavi() {
  static const robot::RobotDescription d = robot::RobotDescription::load(kUrdf);
  return d;
}

// The error of joint_limits() for a layout of these devices, against `robot`.
std::string error_of(const std::string& devices, const robot::RobotDescription& robot = mavi()) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("mavi_limits_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << "baud: 1000000\ndevices:\n" << devices;
  std::string error;
  try {
    joint_limits(load_bus_layout(path.string()), robot);
  } catch (const BusLayoutError& e) {
    error = e.what();
  }
  std::filesystem::remove(path);
  return error;
}

// The error of require_wheel_servos() for the robot's layout with `from` replaced by `to`.
std::string wheel_error_of(const std::string& from, const std::string& to,
                           const robot::RobotDescription& robot = mavi()) {
  std::ifstream in(kLayout);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!from.empty()) {
    const auto at = text.find(from);
    if (at == std::string::npos) return "not in the layout: " + from;
    text.replace(at, from.size(), to);
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("mavi_wheels_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << text;
  std::string error;
  try {
    require_wheel_servos(load_bus_layout(path.string()), robot);
  } catch (const BusLayoutError& e) {
    error = e.what();
  }
  std::filesystem::remove(path);
  return error;
}

TEST(JointLimits, EveryServoOfTheRobotsLayoutGetsItsJointsLimitsFromTheUrdf) {
  const BusLayout layout = load_bus_layout(kLayout);
  const JointLimitsByName limits = joint_limits(layout, mavi());
  for (const DeviceSpec& d : layout.devices) {
    if (!d.is_servo()) continue;
    ASSERT_TRUE(limits.count(d.role)) << d.role;
    const robot::Joint& j = mavi().joint(d.role);
    EXPECT_EQ(limits.at(d.role).lower, j.lower) << d.role;
    EXPECT_EQ(limits.at(d.role).upper, j.upper) << d.role;
    EXPECT_EQ(limits.at(d.role).velocity, j.velocity) << d.role;
  }
  EXPECT_EQ(limits.size(), 15u);  // sensors have none
  EXPECT_DOUBLE_EQ(*limits.at("ptru_tilt").upper, 0.8);
  EXPECT_DOUBLE_EQ(limits.at("lift").velocity, 0.007);
  EXPECT_FALSE(limits.at("front_left_wheel").lower);  // continuous
  EXPECT_DOUBLE_EQ(limits.at("front_left_wheel").velocity, 5.0);
  EXPECT_EQ(&limits_of(limits, *layout.by_role("elbow")), &limits.at("elbow"));
  EXPECT_THROW(limits_of({}, *layout.by_role("elbow")), std::invalid_argument);
}

TEST(JointLimits, AServosJointMustBeTheDescriptionsAndFitTheServo) {
  EXPECT_EQ(error_of("  - {id: 6, model: MX-106(2.0), role: shoulder, mode: position}\n"), "");
  // A joint the URDF does not have: both files, the servo and the joint are named.
  std::string e = error_of("  - {id: 6, model: MX-106(2.0), role: sholder, mode: position}\n");
  EXPECT_NE(e.find("mavi_limits_"), std::string::npos) << e;
  EXPECT_NE(e.find("servo id 6 drives joint 'sholder', which the robot description"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("mavi.urdf does not have"), std::string::npos) << e;
  e = error_of(
      "  - {id: 6, model: MX-106(2.0), role: shoulder, mode: position, lead_m_per_rev: 0.008}\n");
  EXPECT_NE(e.find("'shoulder', a revolute joint in"), std::string::npos) << e;
  EXPECT_NE(e.find("it needs a prismatic joint"), std::string::npos) << e;
  e = error_of("  - {id: 5, model: MX-106(2.0), role: lift, mode: current_based_position}\n");
  EXPECT_NE(e.find("'lift', a prismatic joint"), std::string::npos) << e;
  e = error_of("  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: position}\n");
  EXPECT_NE(e.find("'front_left_wheel', which has no position limits"), std::string::npos) << e;
  EXPECT_EQ(error_of("  - {id: 1, model: MX-106(2.0), role: front_left_wheel, mode: velocity}\n"),
            "");
}

TEST(JointLimits, EveryWheelOfTheDescriptionsBaseMustBeAVelocityServoOfTheLayout) {
  EXPECT_EQ(wheel_error_of("", ""), "");  // the robot's own layout drives all four
  // A wheel left out: the base would drive on the other three. Both files and the wheel named.
  const std::string rear_left =
      "  - {id: 3, model: MX-106(2.0), role: rear_left_wheel, mode: velocity, direction: 1}\n";
  std::string e = wheel_error_of(rear_left, "");
  EXPECT_NE(e.find("mavi_wheels_"), std::string::npos) << e;
  EXPECT_NE(e.find("no velocity-mode servo drives the Mecanum wheel 'rear_left_wheel'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("mavi.urdf (the layout has no servo for it)"), std::string::npos) << e;
  // There, but not counted as a wheel by the bus cycle (it is not in velocity mode).
  e = wheel_error_of("role: rear_left_wheel, mode: velocity", "role: rear_left_wheel, mode: pwm");
  EXPECT_NE(e.find("'rear_left_wheel'"), std::string::npos) << e;
  EXPECT_NE(e.find("(servo id 3 is not in velocity mode)"), std::string::npos) << e;
  // A description without a Mecanum base has no wheel to check, whatever the layout.
  const auto arm_only = robot::RobotDescription::parse(
      "<robot name=\"arm_only\"><link name=\"base_link\"/><link name=\"upper_arm\"/>"
      "<joint name=\"shoulder\" type=\"revolute\"><parent link=\"base_link\"/>"
      "<child link=\"upper_arm\"/><axis xyz=\"0 1 0\"/>"
      "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>",
      "arm_only.urdf");
  ASSERT_THROW(arm_only.wheel_base(), robot::RobotDescriptionError);
  EXPECT_EQ(wheel_error_of(rear_left, "", arm_only), "");
}

TEST(JointLimits, AVelocityLimitBeyondTheServosCeilingIsAnError) {
  // 0.05 m/s on an 8 mm lead is 39 rad/s at the motor; the MX-106 turns at most 24.5.
  std::string text = mavi().urdf_text();
  const std::string from = "upper=\"0.60\" velocity=\"0.007\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "upper=\"0.60\" velocity=\"0.05\"");
  const auto fast = robot::RobotDescription::parse(text, "fast.urdf");
  const std::string lift =
      "  - {id: 5, model: MX-106(2.0), role: lift, mode: current_based_position, lead_m_per_rev: "
      "0.008}\n";
  EXPECT_EQ(error_of(lift), "");
  const std::string e = error_of(lift, fast);
  EXPECT_NE(e.find("velocity limit 0.05 in fast.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("beyond the MX-106's"), std::string::npos) << e;
}

}  // namespace
}  // namespace mavi::dcm
