// params/station.yaml's named poses are poses the arm reaches (the manipulator's own kinematics
// and params/mavi.urdf), the orientation they send is the one the manipulator reads back, and a
// bad file is a clear error.
#include "mavi/station/named_poses.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "mavi/manipulator/arm_description.hpp"
#include "mavi/manipulator/arm_kinematics.hpp"
#include "mavi/manipulator/tool_frame.hpp"
#include "mavi/robot/robot_description.hpp"

namespace mavi::station {
namespace {

const std::string kParams = std::string(MAVI_SOURCE_DIR) + "/params/";

TEST(NamedPoses, TheStationsPosesAreReachable) {
  const auto robot = robot::RobotDescription::load(kParams + "mavi.urdf");
  const auto arm = manipulator::load_arm_description(kParams + "arm.yaml", robot);
  const auto poses = load_named_poses(kParams + "station.yaml");
  ASSERT_GE(poses.size(), 3u);
  for (const NamedPose& p : poses) {
    const Quaternion q = tool_orientation(p.roll, p.pitch, p.yaw);
    const auto in_arm =
        manipulator::arm_pose_from_base(arm.mount, {p.x, p.y, p.z}, {q.w, q.x, q.y, q.z});
    ASSERT_TRUE(in_arm) << p.name;
    EXPECT_TRUE(manipulator::reachable(arm.geometry, arm.limits, *in_arm)) << p.name;
    // The manipulator reads back the angles that were sent.
    EXPECT_NEAR(in_arm->pitch, p.pitch, 1e-9) << p.name;
    EXPECT_NEAR(in_arm->roll, p.roll, 1e-9) << p.name;
  }
}

TEST(NamedPoses, ToolOrientationIsRzRyMinusPitchRx) {
  for (const auto& [r, p, y] : {std::tuple{0.3, -0.4, 1.2}, {-1.0, 0.7, -2.5}, {0.0, 0.0, 0.0}}) {
    const Eigen::Quaterniond expected = Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(-p, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX());
    const Quaternion q = tool_orientation(r, p, y);
    EXPECT_NEAR(std::fabs(expected.w() * q.w + expected.x() * q.x + expected.y() * q.y +
                          expected.z() * q.z),
                1.0, 1e-12);
  }
}

class BadFiles : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(BadFiles, AreAnErrorNamingTheFile) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("mavi_named_poses_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << GetParam().first;
  try {
    load_named_poses(path.string());
    FAIL() << GetParam().first;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(GetParam().second), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(
    NamedPoses, BadFiles,
    ::testing::Values(
        std::pair{"poses: []", "unknown key 'poses'"},
        std::pair{"named_poses: 3", "must be a list"},
        std::pair{"named_poses:\n  - {x: 0.5, y: 0, z: 0.5}", "needs a name"},
        std::pair{"named_poses:\n  - {name: a, x: 0.5, y: 0}", "'a' has no z"},
        std::pair{"named_poses:\n  - {name: a, x: 0.5, y: 0, z: .nan}", "not finite"},
        std::pair{"named_poses:\n  - {name: a, x: 0.5, y: 0, z: high}", "not a number"},
        std::pair{"named_poses:\n  - {name: a, x: 0.5, y: 0, z: 0.5, pich: 1}",
                  "unknown key 'pich'"},
        std::pair{"named_poses:\n  - {name: a, x: 0.5, y: 0, z: 0.5}\n  - {name: a, x: 0.5, y: 0, "
                  "z: 0.6}",
                  "'a' is named twice"},
        std::pair{"named_poses: [\n", ""}));

}  // namespace
}  // namespace mavi::station
