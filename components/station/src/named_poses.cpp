#include "mavi/station/named_poses.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <stdexcept>

namespace mavi::station {

std::vector<NamedPose> load_named_poses(const std::string& file) {
  const auto fail = [&file](const std::string& what, const YAML::Node& at) -> std::runtime_error {
    return std::runtime_error(file + ":" + std::to_string(at.Mark().line + 1) + ": " + what);
  };
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(file + ": not a map with named_poses");
  for (const auto& entry : root)
    if (entry.first.as<std::string>() != "named_poses")
      throw fail("unknown key '" + entry.first.as<std::string>() + "'", entry.first);
  const YAML::Node list = root["named_poses"];
  if (!list || !list.IsSequence()) throw std::runtime_error(file + ": named_poses must be a list");
  std::vector<NamedPose> poses;
  std::set<std::string> names;
  static const std::set<std::string> kKeys = {"name", "x", "y", "z", "roll", "pitch", "yaw"};
  for (const YAML::Node& item : list) {
    if (!item.IsMap()) throw fail("a named pose must be a map", item);
    for (const auto& kv : item)
      if (!kKeys.count(kv.first.as<std::string>()))
        throw fail("unknown key '" + kv.first.as<std::string>() + "'", kv.first);
    NamedPose p;
    const YAML::Node name = item["name"];
    if (!name || !name.IsScalar() || name.as<std::string>().empty())
      throw fail("a named pose needs a name", item);
    p.name = name.as<std::string>();
    if (!names.insert(p.name).second) throw fail("'" + p.name + "' is named twice", item);
    const auto number = [&](const char* key, bool required) {
      const YAML::Node v = item[key];
      if (!v) {
        if (required) throw fail("'" + p.name + "' has no " + key, item);
        return 0.0;
      }
      double d;
      try {
        d = v.as<double>();
      } catch (const YAML::Exception&) {
        throw fail("'" + p.name + "': " + key + " is not a number", v);
      }
      if (!std::isfinite(d)) throw fail("'" + p.name + "': " + key + " is not finite", v);
      return d;
    };
    p.x = number("x", true);
    p.y = number("y", true);
    p.z = number("z", true);
    p.roll = number("roll", false);
    p.pitch = number("pitch", false);
    p.yaw = number("yaw", false);
    poses.push_back(p);
  }
  return poses;
}

Quaternion tool_orientation(double roll, double pitch, double yaw) {
  // The product of the three half-angle quaternions qz(yaw) · qy(−pitch) · qx(roll), expanded.
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  const double cp = std::cos(-pitch / 2), sp = std::sin(-pitch / 2);
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  return {cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr,
          sy * cp * cr - cy * sp * sr};
}

}  // namespace mavi::station
