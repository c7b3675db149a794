#include "mavi/robot/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <urdf_parser/urdf_parser.h>

namespace mavi::robot {
namespace {

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

const char* to_string(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

Eigen::Isometry3d Joint::transform(double q) const {
  switch (type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      return origin * Eigen::Isometry3d(Eigen::AngleAxisd(q, axis));
    case JointType::kPrismatic:
      return origin * Eigen::Translation3d(q * axis);
    case JointType::kFixed:
      break;
  }
  return origin;
}

RobotDescription RobotDescription::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RobotDescriptionError(path + ": cannot open the robot description");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

RobotDescription RobotDescription::parse(const std::string& urdf_text, const std::string& source) {
  RobotDescription d;
  d.source_ = source;
  d.urdf_text_ = urdf_text;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_text);
  if (!model) d.fail("not a valid URDF (urdfdom's message above says where)");
  d.robot_name_ = model->getName();
  if (!model->getRoot()) d.fail("no root link");
  d.root_ = model->getRoot()->name;
  if (d.root_ != "base_link") d.fail("the root link is '" + d.root_ + "', not base_link (REP 105)");

  std::map<std::string, double> cylinder_radius;
  std::optional<std::array<double, 6>> base_box;  // x_min, x_max, y_min, y_max, z_min, z_max
  d.links_.push_back(d.root_);
  for (const auto& [name, link] : model->links_) {
    if (name != d.root_) d.links_.push_back(name);
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      if (c->geometry->type == urdf::Geometry::CYLINDER) {
        cylinder_radius[name] = std::static_pointer_cast<urdf::Cylinder>(c->geometry)->radius;
      } else if (c->geometry->type == urdf::Geometry::BOX && name == d.root_) {
        const auto& dim = std::static_pointer_cast<urdf::Box>(c->geometry)->dim;
        const auto& p = c->origin.position;
        double yaw_r, pitch_r, roll_r;
        c->origin.rotation.getRPY(roll_r, pitch_r, yaw_r);
        if (std::abs(roll_r) + std::abs(pitch_r) + std::abs(yaw_r) > 1e-9)
          d.fail("base_link's collision box is rotated: the footprint needs it axis-aligned");
        std::array<double, 6> b{p.x - dim.x / 2, p.x + dim.x / 2, p.y - dim.y / 2,
                                p.y + dim.y / 2, p.z - dim.z / 2, p.z + dim.z / 2};
        if (base_box) {
          for (int k = 0; k < 6; k += 2) {
            b[k] = std::min(b[k], (*base_box)[k]);
            b[k + 1] = std::max(b[k + 1], (*base_box)[k + 1]);
          }
        }
        base_box = b;
      }
    }
  }
  for (const auto& [name, j] : model->joints_) {
    Joint joint;
    joint.name = name;
    joint.parent = j->parent_link_name;
    joint.child = j->child_link_name;
    switch (j->type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::kPrismatic;
        break;
      default:
        d.fail("joint '" + name + "': only fixed, revolute, continuous and prismatic joints");
    }
    joint.origin = to_eigen(j->parent_to_joint_origin_transform);
    if (joint.movable()) {
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      if (!(axis.norm() > 1e-9)) d.fail("joint '" + name + "': its axis is zero");
      joint.axis = axis.normalized();
    }
    if (j->limits) {
      if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
        if (!(j->limits->lower < j->limits->upper))
          d.fail("joint '" + name + "': lower limit " + num(j->limits->lower) +
                 " is not below upper " + num(j->limits->upper));
        joint.lower = j->limits->lower;
        joint.upper = j->limits->upper;
      }
      if (!(j->limits->velocity >= 0) || !(j->limits->effort >= 0))
        d.fail("joint '" + name + "': velocity and effort limits must be >= 0");
      joint.velocity = j->limits->velocity;
      joint.effort = j->limits->effort;
    }
    d.joint_to_child_[joint.child] = d.joints_.size();
    d.joints_.push_back(std::move(joint));
  }
  d.derive(cylinder_radius, base_box);
  return d;
}

void RobotDescription::derive(const std::map<std::string, double>& cylinder_radius,
                              const std::optional<std::array<double, 6>>& base_box) {
  if (base_box) {
    const auto& b = *base_box;
    if (std::abs(b[0] + b[1]) > 1e-6 || std::abs(b[2] + b[3]) > 1e-6)
      fail("base_link's collision box is not centred on base_link in x and y");
    footprint_ = {b[1], b[3]};
  }
  // The Mecanum wheels: continuous joints on base_link driving a cylinder.
  std::vector<const Joint*> wheels;
  for (const Joint& j : joints_) {
    if (j.type == JointType::kContinuous && j.parent == root_ && cylinder_radius.count(j.child))
      wheels.push_back(&j);
  }
  if (wheels.empty()) return;
  if (wheels.size() != 4)
    fail(
        "a Mecanum base has four wheels (continuous joints on base_link driving a cylinder); "
        "found " +
        std::to_string(wheels.size()));
  WheelBase w;
  const Joint* slot[4] = {nullptr, nullptr, nullptr, nullptr};
  for (const Joint* j : wheels) {
    const Eigen::Vector3d p = j->origin.translation();
    if (std::abs(p.x()) < 1e-6 || std::abs(p.y()) < 1e-6)
      fail("wheel '" + j->name +
           "' sits on an axis of base_link: neither front nor rear, left nor right");
    const int index = (p.x() > 0 ? 0 : 2) + (p.y() > 0 ? 0 : 1);
    if (slot[index])
      fail("wheels '" + slot[index]->name + "' and '" + j->name + "' share a corner");
    slot[index] = j;
  }
  const double radius = cylinder_radius.at(slot[0]->child);
  const Eigen::Vector3d p0 = slot[0]->origin.translation();
  w.lx = std::abs(p0.x());
  w.ly = std::abs(p0.y());
  w.wheel_radius = radius;
  w.max_wheel_velocity = 0;
  for (int k = 0; k < 4; ++k) {
    const Joint& j = *slot[k];
    const Eigen::Vector3d p = j.origin.translation();
    if (std::abs(std::abs(p.x()) - w.lx) > 1e-6 || std::abs(std::abs(p.y()) - w.ly) > 1e-6)
      fail("wheel '" + j.name + "' at (" + num(p.x()) + ", " + num(p.y()) +
           "): the four wheels must sit at (±lx, ±ly), as '" + slot[0]->name + "' gives (" +
           num(w.lx) + ", " + num(w.ly) + ")");
    if (std::abs(cylinder_radius.at(j.child) - radius) > 1e-9)
      fail("wheel '" + j.name + "': radius " + num(cylinder_radius.at(j.child)) + " is not " +
           num(radius) + " as the others'");
    // The axis in base_link (a joint's origin may turn its frame): +y, so that a positive
    // velocity rolls the robot forward, as the kinematics and the bus's directions assume.
    const Eigen::Vector3d axle = j.origin.linear() * j.axis;
    if (!(axle.y() > 1 - 1e-6))
      fail("wheel '" + j.name + "': its axis must be base_link's +y (the axle; positive rolls " +
           "forward), not (" + num(axle.x()) + ", " + num(axle.y()) + ", " + num(axle.z()) + ")");
    w.joints[static_cast<std::size_t>(k)] = j.name;
    if (j.velocity > 0)
      w.max_wheel_velocity =
          w.max_wheel_velocity > 0 ? std::min(w.max_wheel_velocity, j.velocity) : j.velocity;
  }
  // All four limited, or none: one wheel without a limit would be left out of the base's.
  for (const Joint* j : slot) {
    if (w.max_wheel_velocity > 0 && !(j->velocity > 0))
      fail("wheel '" + j->name + "' has no velocity limit and the others have: give it one");
  }
  if (!(radius > 0)) fail("the wheels' radius must be > 0");
  wheel_base_ = w;
}

void RobotDescription::fail(const std::string& what) const {
  throw RobotDescriptionError(source_ + ": " + what);
}

const Joint* RobotDescription::find_joint(const std::string& name) const {
  for (const Joint& j : joints_)
    if (j.name == name) return &j;
  return nullptr;
}

const Joint& RobotDescription::joint(const std::string& name) const {
  if (const Joint* j = find_joint(name)) return *j;
  fail("no joint '" + name + "'");
}

std::pair<double, double> RobotDescription::position_limits(const std::string& joint_name) const {
  const Joint& j = joint(joint_name);
  if (!j.lower || !j.upper) fail("joint '" + joint_name + "' has no position limits");
  return {*j.lower, *j.upper};
}

bool RobotDescription::has_frame(const std::string& frame) const {
  return std::find(links_.begin(), links_.end(), frame) != links_.end();
}

std::vector<std::string> RobotDescription::frames() const { return links_; }

std::vector<const Joint*> RobotDescription::chain(const std::string& frame) const {
  if (!has_frame(frame)) fail("no frame '" + frame + "'");
  std::vector<const Joint*> out;
  std::string at = frame;
  while (at != root_) {
    const auto it = joint_to_child_.find(at);
    if (it == joint_to_child_.end()) fail("frame '" + frame + "' does not hang from base_link");
    out.push_back(&joints_[it->second]);
    at = joints_[it->second].parent;
  }
  std::reverse(out.begin(), out.end());
  return out;
}

Eigen::Isometry3d RobotDescription::fixed_transform(const std::string& frame) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const Joint* j : chain(frame)) {
    if (j->movable())
      fail("frame '" + frame + "' moves with joint '" + j->name + "': it has no fixed mount");
    t = t * j->origin;
  }
  return t;
}

Eigen::Isometry3d RobotDescription::transform(
    const std::string& frame, const std::function<double(const std::string&)>& position) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const Joint* j : chain(frame)) t = t * j->transform(j->movable() ? position(j->name) : 0.0);
  return t;
}

PlanarMount RobotDescription::planar_mount(const std::string& frame) const {
  const Eigen::Isometry3d t = fixed_transform(frame);
  const Eigen::Vector3d x_axis = t.linear().col(0);
  const Eigen::Vector3d z_axis = t.linear().col(2);
  if (std::abs(z_axis.z() - 1) > 1e-6)
    fail("frame '" + frame + "' is tilted: a planar mount needs its z axis up");
  const Eigen::Vector3d p = t.translation();
  return {frame, p.x(), p.y(), p.z(), std::atan2(x_axis.y(), x_axis.x())};
}

const WheelBase& RobotDescription::wheel_base() const {
  if (!wheel_base_)
    fail("no Mecanum base (four continuous joints on base_link driving a cylinder)");
  return *wheel_base_;
}

std::vector<PlanarMount> RobotDescription::numbered_mounts(const std::string& prefix) const {
  std::vector<PlanarMount> out;
  while (has_frame(prefix + std::to_string(out.size())))
    out.push_back(planar_mount(prefix + std::to_string(out.size())));
  return out;
}

}  // namespace mavi::robot
