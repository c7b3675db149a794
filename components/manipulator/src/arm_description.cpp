#include "mavi/manipulator/arm_description.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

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

}  // namespace

ArmDescription load_arm_description(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ArmDescriptionError(path + ": " + e.what());
  }
  const Reader r(path);
  ArmDescription d;
  r.keys(root, "the arm description", {"mount", "geometry", "joints", "statics", "grippers"});

  const YAML::Node m = root["mount"];
  r.keys(m, "mount", {"x", "y", "z", "yaw"});
  d.mount = {r.number(m["x"], "mount.x"), r.number(m["y"], "mount.y"), r.number(m["z"], "mount.z"),
             r.number(m["yaw"], "mount.yaw")};

  const YAML::Node g = root["geometry"];
  r.keys(g, "geometry", {"l0", "l1", "l2", "l3", "l4", "l5"});
  d.geometry = {r.number(g["l0"], "geometry.l0"),   r.positive(g["l1"], "geometry.l1"),
                r.positive(g["l2"], "geometry.l2"), r.number(g["l3"], "geometry.l3"),
                r.number(g["l4"], "geometry.l4"),   r.number(g["l5"], "geometry.l5")};
  if (d.geometry.l4 + d.geometry.l5 <= 0) r.fail(g, "l4 + l5 must be > 0");

  const YAML::Node j = root["joints"];
  r.keys(j, "joints", {"names", "lower", "upper", "max_velocity", "max_acceleration"});
  if (!j["names"].IsSequence() || j["names"].size() != 6)
    r.fail(j["names"], "joints.names must list the 6 bus roles: lift, θ1, θ2, θ3, θ4, θ5");
  for (std::size_t i = 0; i < 6; ++i) {
    const YAML::Node name = j["names"][i];
    if (!name.IsScalar() || name.Scalar().empty()) r.fail(name, "joints.names must be 6 bus roles");
    d.joint_names[i] = name.Scalar();
    for (std::size_t k = 0; k < i; ++k) {
      if (d.joint_names[k] == d.joint_names[i])
        r.fail(name, "joint '" + d.joint_names[i] + "' is named twice");
    }
  }
  d.limits.lower = r.six(j["lower"], "joints.lower", false);
  d.limits.upper = r.six(j["upper"], "joints.upper", false);
  for (std::size_t i = 0; i < 6; ++i) {
    if (!(d.limits.lower[i] < d.limits.upper[i]))
      r.fail(j["lower"], "joints.lower must be below joints.upper for " + d.joint_names[i]);
  }
  d.motion.max_velocity = r.six(j["max_velocity"], "joints.max_velocity", true);
  d.motion.max_acceleration = r.six(j["max_acceleration"], "joints.max_acceleration", true);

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
    r.fail(grippers, "grippers must map a bus role to {open_position, closed_position, max_width}");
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
    r.keys(kv.second, "grippers." + spec.role, {"open_position", "closed_position", "max_width"});
    spec.open_position = r.number(kv.second["open_position"], "open_position");
    spec.closed_position = r.number(kv.second["closed_position"], "closed_position");
    spec.max_width = r.positive(kv.second["max_width"], "max_width");
    if (std::fabs(spec.closed_position - spec.open_position) < 1e-3)
      r.fail(kv.second, "open_position and closed_position must differ");
    d.grippers.push_back(spec);
  }
  return d;
}

}  // namespace mavi::manipulator
