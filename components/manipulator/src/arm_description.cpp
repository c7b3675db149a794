#include "mavi/manipulator/arm_description.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "mavi/robot/robot_description.hpp"

namespace mavi::manipulator {
namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw ArmDescriptionError(
        path_ + (n.Mark().line >= 0 ? ":" + std::to_string(n.Mark().line + 1) : "") + ": " + what);
  }
  // A map with exactly these keys (all required).
  void keys(const YAML::Node& n, const std::string& where,
            const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, where + " must be a map");
    for (const auto& kv : n) {
      const auto key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
      }
    }
    for (const auto& a : allowed) {
      if (!n[a]) fail(n, where + " has no " + a);
    }
  }
  double number(const YAML::Node& n, const std::string& key) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key + " = '" + (n.IsScalar() ? n.Scalar() : "?") + "' is not a number");
    }
    if (!std::isfinite(v)) fail(n, key + " is not finite");
    return v;
  }
  double positive(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v > 0)) fail(n, key + " must be > 0");
    return v;
  }
  JointVector six(const YAML::Node& n, const std::string& key, bool must_be_positive) const {
    if (!n.IsSequence() || n.size() != 6)
      fail(n, key + " must list 6 values: lift, θ1, θ2, θ3, θ4, θ5");
    JointVector v{};
    for (std::size_t i = 0; i < 6; ++i)
      v[i] = must_be_positive ? positive(n[i], key) : number(n[i], key);
    return v;
  }

 private:
  std::string path_;
};

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << '(';
  for (int k = 0; k < 3; ++k) out << (k ? " " : "") << (v[k] == 0 ? 0.0 : v[k]);  // never "-0"
  out << ')';
  return out.str();
}

// The arm's kinematic chain in the robot description (see the header): the mount, l0..l5, the
// joints' names and limits. Every check names the joint.
void read_chain(const robot::RobotDescription& robot, ArmDescription& d) {
  using robot::JointType;
  const std::string urdf = robot.source();
  if (!robot.has_frame(kToolFrame))
    throw ArmDescriptionError(urdf + ": no frame '" + kToolFrame + "', the arm's tool point");
  const std::vector<const robot::Joint*> chain = robot.chain(kToolFrame);
  static const char* const kRoles[8] = {"the arm's mount", "the lift",       "θ1 (shoulder)",
                                        "θ2 (elbow)",      "θ3 (wrist yaw)", "θ4 (wrist pitch)",
                                        "θ5 (wrist roll)", "the tool point"};
  if (chain.size() != 8) {
    std::string names;
    for (const auto* j : chain) names += (names.empty() ? "" : ", ") + j->name;
    throw ArmDescriptionError(urdf + ": the chain from base_link to " + kToolFrame + " is " +
                              names +
                              "; the cylindrical arm's has 8 joints: a fixed mount, the "
                              "prismatic lift, five revolute joints and the fixed tool point");
  }
  auto fail = [&](std::size_t k, const std::string& what) {
    throw ArmDescriptionError(urdf + ": joint '" + chain[k]->name + "' (" + kRoles[k] +
                              "): " + what);
  };
  static const JointType kTypes[8] = {
      JointType::kFixed,    JointType::kPrismatic, JointType::kRevolute, JointType::kRevolute,
      JointType::kRevolute, JointType::kRevolute,  JointType::kRevolute, JointType::kFixed};
  static const Eigen::Vector3d kAxes[8] = {Eigen::Vector3d::Zero(),  Eigen::Vector3d::UnitZ(),
                                           Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                           Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY(),
                                           Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero()};
  // Where each joint's origin must lie in its parent: on one axis (0 x, 2 z), at the length it
  // gives; the mount anywhere, the lift at the arm frame's origin.
  static const int kAlong[8] = {-1, -1, 2, 0, 0, 0, 0, 0};
  double lengths[8] = {};
  for (std::size_t k = 0; k < 8; ++k) {
    const robot::Joint& j = *chain[k];
    if (j.type != kTypes[k])
      fail(k, std::string("must be ") + robot::to_string(kTypes[k]) + ", not " +
                  robot::to_string(j.type));
    if (j.movable() && (j.axis - kAxes[k]).norm() > 1e-9)
      fail(k, "its axis must be " + vector_text(kAxes[k]) + ", not " + vector_text(j.axis));
    const Eigen::Vector3d p = j.origin.translation();
    if (k == 0) continue;  // the mount: below
    if (!j.origin.linear().isIdentity(1e-9))
      fail(k, "its origin is rotated; the arm's joint frames are parallel (rpy 0 0 0)");
    for (int axis = 0; axis < 3; ++axis) {
      if (axis != kAlong[k] && std::abs(p[axis]) > 1e-9)
        fail(k, "its origin " + vector_text(p) + " must lie " +
                    (kAlong[k] < 0 ? std::string("at its parent's origin")
                                   : std::string("on its parent's ") + "xyz"[kAlong[k]] + " axis"));
    }
    if (kAlong[k] >= 0) lengths[k] = p[kAlong[k]];
    if (j.movable() && (!j.lower || !j.upper)) fail(k, "it has no position limits");
  }
  // The mount: a translation and a turn about z (the lift stands vertical).
  const Eigen::Isometry3d& m = chain[0]->origin;
  if (std::abs(m.linear()(2, 2) - 1) > 1e-9)
    fail(0, "it is tilted; the lift must stand vertical (a turn about z only)");
  d.mount = {m.translation().x(), m.translation().y(), m.translation().z(),
             std::atan2(m.linear()(1, 0), m.linear()(0, 0))};
  d.geometry = {lengths[2], lengths[3], lengths[4], lengths[5], lengths[6], lengths[7]};
  if (!(d.geometry.l1 > 0)) fail(3, "l1, the upper arm, must be > 0");
  if (!(d.geometry.l2 > 0)) fail(4, "l2, the forearm, must be > 0");
  if (d.geometry.l4 + d.geometry.l5 <= 0) fail(7, "l4 + l5, wrist pitch to tool, must be > 0");
  for (std::size_t i = 0; i < 6; ++i) {
    d.joint_names[i] = chain[i + 1]->name;
    d.limits.lower[i] = *chain[i + 1]->lower;
    d.limits.upper[i] = *chain[i + 1]->upper;
  }
}

}  // namespace

ArmDescription load_arm_description(const std::string& path, const robot::RobotDescription& robot) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ArmDescriptionError(path + ": " + e.what());
  }
  const Reader r(path);
  ArmDescription d;
  r.keys(root, "the arm description", {"joints", "statics", "grippers"});
  read_chain(robot, d);

  // The controller's limits, within the joints' own (the servos' ceilings, in the URDF).
  const YAML::Node j = root["joints"];
  r.keys(j, "joints", {"max_velocity", "max_acceleration"});
  d.motion.max_velocity = r.six(j["max_velocity"], "joints.max_velocity", true);
  d.motion.max_acceleration = r.six(j["max_acceleration"], "joints.max_acceleration", true);
  for (std::size_t i = 0; i < 6; ++i) {
    const double own = robot.joint(d.joint_names[i]).velocity;
    if (own > 0 && d.motion.max_velocity[i] > own + 1e-12)
      r.fail(j["max_velocity"][i], "joints.max_velocity " + number(d.motion.max_velocity[i]) +
                                       " for " + d.joint_names[i] + " is beyond its limit " +
                                       number(own) + " in " + robot.source());
  }

  const YAML::Node s = root["statics"];
  r.keys(
      s, "statics",
      {"torque_constant_nm_per_a", "motor_viscous_a_per_rad_s", "motor_inertia_a_per_rad_s2",
       "lift_lead_m_per_rev", "lift_efficiency", "lifted_mass_kg", "wrist_mass_kg", "wrist_com_m"});
  d.statics.torque_constant_nm_per_a =
      r.positive(s["torque_constant_nm_per_a"], "statics.torque_constant_nm_per_a");
  d.statics.motor_viscous_a_per_rad_s =
      r.number(s["motor_viscous_a_per_rad_s"], "statics.motor_viscous_a_per_rad_s");
  d.statics.motor_inertia_a_per_rad_s2 =
      r.number(s["motor_inertia_a_per_rad_s2"], "statics.motor_inertia_a_per_rad_s2");
  d.statics.lift_lead_m_per_rev =
      r.positive(s["lift_lead_m_per_rev"], "statics.lift_lead_m_per_rev");
  d.statics.lift_efficiency = r.positive(s["lift_efficiency"], "statics.lift_efficiency");
  if (d.statics.lift_efficiency > 1)
    r.fail(s["lift_efficiency"], "statics.lift_efficiency must be <= 1");
  d.statics.lifted_mass_kg = r.number(s["lifted_mass_kg"], "statics.lifted_mass_kg");
  d.statics.wrist_mass_kg = r.number(s["wrist_mass_kg"], "statics.wrist_mass_kg");
  d.statics.wrist_com_m = r.number(s["wrist_com_m"], "statics.wrist_com_m");
  if (d.statics.lifted_mass_kg < 0 || d.statics.wrist_mass_kg < 0) r.fail(s, "masses must be >= 0");

  const YAML::Node grippers = root["grippers"];
  if (!grippers.IsMap())
    r.fail(grippers,
           "grippers must map a joint of " + robot.source() + " to {closed_at, max_width}");
  for (const auto& kv : grippers) {
    GripperSpec spec;
    spec.role = kv.first.Scalar();
    for (const auto& joint : d.joint_names) {
      if (joint == spec.role) r.fail(kv.first, "gripper '" + spec.role + "' is also an arm joint");
    }
    for (const auto& other : d.grippers) {
      if (other.role == spec.role)
        r.fail(kv.first, "gripper '" + spec.role + "' is described twice");
    }
    const robot::Joint* joint = robot.find_joint(spec.role);
    if (!joint || joint->type != robot::JointType::kRevolute || !joint->lower || !joint->upper)
      r.fail(kv.first, "gripper '" + spec.role + "' is not a revolute joint with limits in " +
                           robot.source());
    r.keys(kv.second, "grippers." + spec.role, {"closed_at", "max_width"});
    // The joint's limits are the fingers' stops: one end closes them, the other opens them fully.
    const std::string closed_at = kv.second["closed_at"].Scalar();
    if (closed_at != "lower" && closed_at != "upper")
      r.fail(kv.second["closed_at"], "grippers." + spec.role + ".closed_at is '" + closed_at +
                                         "' (allowed: lower, upper: the joint's limit in " +
                                         robot.source() + " where the fingers touch)");
    spec.closed_position = closed_at == "upper" ? *joint->upper : *joint->lower;
    spec.open_position = closed_at == "upper" ? *joint->lower : *joint->upper;
    spec.max_width = r.positive(kv.second["max_width"], "max_width");
    d.grippers.push_back(spec);
  }
  return d;
}

}  // namespace mavi::manipulator
