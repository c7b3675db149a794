// params/mavi.urdf against the project's own kinematics, whose derivations are the truth: the tool
// pose through the URDF's arm chain against mavi::manipulator's forward kinematics (arm.yaml's
// mount and lengths), and the head's orientation through the PTRU chain against
// mavi::ptru::orientation_of. For many seeded random joint vectors, to 1e-9 m and 1e-9 rad: a
// wrong axis sign, a swapped origin or a joint order that differs shows at once. Here, in tests/,
// because the robot library must not depend on the manipulator's or the PTRU's.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <string>

#include "mavi/manipulator/arm_description.hpp"
#include "mavi/manipulator/arm_kinematics.hpp"
#include "mavi/manipulator/tool_frame.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/robot/robot_description.hpp"

namespace {

using mavi::robot::RobotDescription;

const RobotDescription& urdf() {
  static const RobotDescription d = RobotDescription::load(MAVI_ROBOT_URDF);
  return d;
}

const mavi::manipulator::ArmDescription& arm() {
  static const mavi::manipulator::ArmDescription a = mavi::manipulator::load_arm_description(
      std::string(MAVI_SOURCE_DIR) + "/params/arm.yaml", urdf());
  return a;
}

// The rotation angle between two rotations, in [0, π].
double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

Eigen::Vector3d position_of(const Eigen::Isometry3d& t) { return t.translation(); }

TEST(UrdfKinematics, TheArmMountIsTheManipulatorsArmFrame) {
  const auto& m = arm().mount;
  const Eigen::Isometry3d t = urdf().fixed_transform("arm_base_link");
  EXPECT_NEAR((t.translation() - Eigen::Vector3d(m.x, m.y, m.z)).norm(), 0, 1e-12);
  EXPECT_NEAR(angle_between(t.linear(),
                            Eigen::AngleAxisd(m.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix()),
              0, 1e-12);
}

TEST(UrdfKinematics, TheToolPoseThroughTheUrdfIsTheManipulatorsForwardKinematics) {
  std::mt19937 rng(17);
  const auto& a = arm();
  double worst_position = 0, worst_rotation = 0;
  for (int n = 0; n < 5000; ++n) {
    mavi::manipulator::JointVector q;
    std::map<std::string, double> by_name;
    for (std::size_t i = 0; i < q.size(); ++i) {
      std::uniform_real_distribution<double> u(a.limits.lower[i], a.limits.upper[i]);
      q[i] = u(rng);
      by_name[a.joint_names[i]] = q[i];
    }
    // The manipulator: the arm pose in the arm frame, then into base_link as a position and a
    // quaternion (tool_frame.hpp: R = Rz(φ) · Ry(−θ) · Rx(ψ)).
    const mavi::manipulator::ArmPose pose = mavi::manipulator::forward_kinematics(a.geometry, q);
    mavi::manipulator::Vec3 p;
    Eigen::Quaterniond r;
    mavi::manipulator::base_from_arm_pose(a.mount, pose, p, r);
    const Eigen::Matrix3d expected = r.toRotationMatrix();
    // The URDF: base_link -> tool_link with the same joints, by name; the chain passes
    // arm_base_link, so the mount is composed in.
    const Eigen::Isometry3d t =
        urdf().transform("tool_link", [&](const std::string& joint) { return by_name.at(joint); });
    const double dp = (position_of(t) - Eigen::Vector3d(p[0], p[1], p[2])).norm();
    const double dr = angle_between(t.linear(), expected);
    worst_position = std::max(worst_position, dp);
    worst_rotation = std::max(worst_rotation, dr);
    ASSERT_LT(dp, 1e-9) << "sample " << n;
    ASSERT_LT(dr, 1e-9) << "sample " << n;
  }
  std::printf("tool pose: worst %.3g m, %.3g rad over 5000 joint vectors\n", worst_position,
              worst_rotation);
}

TEST(UrdfKinematics, TheArmChainNamesTheManipulatorsJointsInItsOrder) {
  const auto chain = urdf().chain("tool_link");
  std::vector<std::string> movable;
  for (const auto* j : chain)
    if (j->movable()) movable.push_back(j->name);
  EXPECT_EQ(movable, std::vector<std::string>(arm().joint_names.begin(), arm().joint_names.end()));
}

TEST(UrdfKinematics, TheHeadOrientationThroughTheUrdfIsThePtrusMapping) {
  std::mt19937 rng(29);
  // Beyond the joints' limits too: the axes must agree everywhere, not only where the head goes.
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  double worst = 0;
  for (int n = 0; n < 5000; ++n) {
    const mavi::ptru::PtruAngles a{u(rng), u(rng) / 2, u(rng)};
    const Eigen::Quaterniond q = mavi::ptru::orientation_of(a);
    const Eigen::Matrix3d expected = q.toRotationMatrix();
    const std::map<std::string, double> by_name{
        {"ptru_pan", a.pan}, {"ptru_tilt", a.tilt}, {"ptru_roll", a.roll}};
    const Eigen::Isometry3d t =
        urdf().transform("head_link", [&](const std::string& joint) { return by_name.at(joint); });
    const double d = angle_between(t.linear(), expected);
    worst = std::max(worst, d);
    ASSERT_LT(d, 1e-9) << "sample " << n << ": pan " << a.pan << ", tilt " << a.tilt << ", roll "
                       << a.roll;
  }
  std::printf("head orientation: worst %.3g rad over 5000 angle triples\n", worst);
}

TEST(UrdfKinematics, TheHeadTurnsAboutOnePointAsThePtrusMappingAssumes) {
  // head_mapping.hpp has no translation: the three axes meet in one point, so the head's origin
  // stays put whatever the angles.
  const auto at = [](double pan, double tilt, double roll) {
    const std::map<std::string, double> by_name{
        {"ptru_pan", pan}, {"ptru_tilt", tilt}, {"ptru_roll", roll}};
    return urdf()
        .transform("head_link", [&](const std::string& joint) { return by_name.at(joint); })
        .translation();
  };
  EXPECT_NEAR((at(0.7, -0.4, 0.3) - at(0, 0, 0)).norm(), 0, 1e-12);
}

}  // namespace
