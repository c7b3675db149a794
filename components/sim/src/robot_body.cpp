#include "mavi/sim/robot_body.hpp"

#include <cmath>

namespace mavi::sim {
namespace {

bool unrotated(const Eigen::Isometry3d& t) { return t.linear().isIdentity(1e-9); }

}  // namespace

RobotBody robot_body(const robot::RobotDescription& robot) {
  auto fail = [&](const std::string& what) {
    throw robot::RobotDescriptionError(robot.source() + ": the simulated body: " + what);
  };
  RobotBody b;
  b.wheels = robot.wheel_base();
  b.footprint = robot.footprint();
  if (!(b.footprint.half_length > 0 && b.footprint.half_width > 0))
    fail("no footprint (a collision box on base_link)");
  b.lidar = robot.planar_mount("laser");
  b.ultrasonics = robot.numbered_mounts("ultrasonic_");

  // The head: pan, tilt, roll through one point, as head_pose() stacks them.
  const std::vector<const robot::Joint*> head = robot.chain("head_link");
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitX()};
  const char* const roles[3] = {"pan about z", "tilt about y", "roll about x"};
  if (head.size() != 3)
    fail("head_link must hang from base_link by three joints (pan, tilt, roll), not " +
         std::to_string(head.size()));
  for (std::size_t k = 0; k < 3; ++k) {
    const robot::Joint& j = *head[k];
    if (j.type != robot::JointType::kRevolute || (j.axis - axes[k]).norm() > 1e-9)
      fail("joint '" + j.name + "' must be the head's " + roles[k] + " (revolute, axis " +
           (k == 0   ? "0 0 1"
            : k == 1 ? "0 1 0"
                     : "1 0 0") +
           ")");
    if (!unrotated(j.origin) || (k > 0 && j.origin.translation().norm() > 1e-9))
      fail("joint '" + j.name +
           "': the head's joints turn about one point, the pan joint's origin (unrotated; tilt "
           "and roll at zero offset)");
    b.head_joints[k] = j.name;
  }
  const Eigen::Vector3d offset = head[0]->origin.translation();
  b.head_offset = {offset.x(), offset.y(), offset.z()};

  // The stereo pair, symmetric about head_link along its y.
  auto on_head = [&](const std::string& frame) {
    const std::vector<const robot::Joint*> c = robot.chain(frame);
    if (c.size() != head.size() + 1 || c.back()->movable() || c.back()->parent != "head_link")
      fail("frame '" + frame + "' must be fixed on head_link");
    if (!unrotated(c.back()->origin)) fail("frame '" + frame + "' must be unrotated on head_link");
    return c.back()->origin.translation();
  };
  const Eigen::Vector3d left = on_head("stereo_left"), right = on_head("stereo_right");
  if (std::abs(left.x()) > 1e-9 || std::abs(left.z()) > 1e-9 || (left + right).norm() > 1e-9 ||
      !(left.y() > 0))
    fail("stereo_left and stereo_right must sit at (0, ±baseline/2, 0) on head_link, left at +y");
  b.baseline = left.y() - right.y();

  // The IMUs: unrotated on their parents (the modules report in those axes).
  const Eigen::Isometry3d body_imu = robot.fixed_transform("body_imu_link");
  if (!unrotated(body_imu)) fail("frame 'body_imu_link' must be unrotated on base_link");
  b.body_imu_x = body_imu.translation().x();
  b.body_imu_y = body_imu.translation().y();
  on_head("head_imu_link");
  return b;
}

}  // namespace mavi::sim
