#include "mavi/dcm/bus_layout.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace mavi::dcm {

const DeviceSpec* BusLayout::by_id(std::uint8_t id) const {
  for (const auto& d : devices) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

const DeviceSpec* BusLayout::by_role(const std::string& role) const {
  for (const auto& d : devices) {
    if (d.role == role) return &d;
  }
  return nullptr;
}

const std::vector<std::string>& sensor_roles() {
  static const std::vector<std::string> roles = [] {
    std::vector<std::string> r = {"body_imu", "head_imu", "force_sensing"};
    for (int i = 0; i < 12; ++i) r.push_back("ultrasonic_" + std::to_string(i));
    return r;
  }();
  return roles;
}

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// The model a sensor role needs.
std::string model_for_sensor(const std::string& role) {
  if (role == "body_imu" || role == "head_imu") return imu_module().name;
  if (role == "force_sensing") return force_module().name;
  return ultrasonic_module().name;
}

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw BusLayoutError(
        path_ + (n.Mark().line >= 0 ? ":" + std::to_string(n.Mark().line + 1) : "") + ": " + what);
  }
  template <class T>
  T get(const YAML::Node& n, const std::string& key, const std::string& what) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key + " = '" + (n.IsScalar() ? n.Scalar() : "?") + "' is not " + what);
    }
  }
  double number(const YAML::Node& n, const std::string& key) const {
    const double v = get<double>(n, key, "a number");
    if (!std::isfinite(v)) fail(n, key + " is not finite");
    return v;
  }

 private:
  std::string path_;
};

OperatingMode parse_mode(const Reader& r, const YAML::Node& n) {
  static const std::map<std::string, OperatingMode> modes = {
      {"current", OperatingMode::kCurrent},
      {"velocity", OperatingMode::kVelocity},
      {"position", OperatingMode::kPosition},
      {"extended_position", OperatingMode::kExtendedPosition},
      {"current_based_position", OperatingMode::kCurrentBasedPosition},
      {"pwm", OperatingMode::kPwm}};
  const std::string name = r.get<std::string>(n, "mode", "a mode name");
  auto it = modes.find(name);
  if (it == modes.end()) {
    r.fail(n, "mode '" + name +
                  "' (allowed: current, velocity, position, extended_position, "
                  "current_based_position, pwm)");
  }
  return it->second;
}

DeviceSpec read_device(const Reader& r, const YAML::Node& n) {
  static const std::set<std::string> keys = {"id",         "model",          "role",
                                             "mode",       "direction",      "offset",
                                             "gear_ratio", "lead_m_per_rev", "max_current"};
  if (!n.IsMap()) r.fail(n, "a device is a map {id, model, role, ...}");
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    if (key == "min" || key == "max" || key == "max_velocity")
      r.fail(kv.first, "unknown key '" + key +
                           "': a joint's limits are the robot description's (urdf_file, "
                           "params/mavi.urdf), not the bus layout's");
    if (!keys.count(key))
      r.fail(kv.first,
             "unknown key '" + key + "' (allowed: " + join({keys.begin(), keys.end()}) + ")");
    if (!seen.insert(key).second) r.fail(kv.first, "key '" + key + "' given twice");
  }
  for (const char* required : {"id", "model", "role"}) {
    if (!n[required]) r.fail(n, std::string("device without ") + required);
  }
  DeviceSpec d;
  const int id = r.get<int>(n["id"], "id", "an integer");
  if (id < 0 || id > kMaxId) r.fail(n["id"], "id " + std::to_string(id) + " is outside [0, 252]");
  d.id = static_cast<std::uint8_t>(id);
  const std::string model = r.get<std::string>(n["model"], "model", "a model name");
  d.model = find_model(model);
  if (!d.model)
    r.fail(n["model"], "unknown model '" + model + "' (known: " + join(model_names()) + ")");
  d.role = r.get<std::string>(n["role"], "role", "a role name");
  if (d.role.empty()) r.fail(n["role"], "role is empty");
  const auto& sensors = sensor_roles();
  const bool sensor_role = std::find(sensors.begin(), sensors.end(), d.role) != sensors.end();
  if (d.model != &mx106()) {
    // A sensor module: its role says what it measures, and which module that takes.
    if (!sensor_role)
      r.fail(n["role"], "unknown sensor role '" + d.role + "' for a " + model +
                            " (known: " + join(sensors) + ")");
    if (model != model_for_sensor(d.role)) {
      r.fail(n["model"],
             "role " + d.role + " needs a " + model_for_sensor(d.role) + ", not a " + model);
    }
    for (const char* servo_key :
         {"mode", "direction", "offset", "gear_ratio", "lead_m_per_rev", "max_current"}) {
      if (n[servo_key])
        r.fail(n[servo_key], std::string(servo_key) + " is for servos, not for " + d.role);
    }
    return d;
  }
  // A servo: its role is the joint it drives (a joint of the robot description, checked by
  // whoever reads the description beside the layout: joint_limits.hpp).
  if (sensor_role)
    r.fail(n["model"],
           "role " + d.role + " needs a " + model_for_sensor(d.role) + ", not a " + model);
  if (!n["mode"]) r.fail(n, "servo " + d.role + " without mode");
  d.mode = parse_mode(r, n["mode"]);
  if (n["direction"]) {
    d.direction = r.get<int>(n["direction"], "direction", "1 or -1");
    if (d.direction != 1 && d.direction != -1) r.fail(n["direction"], "direction must be 1 or -1");
  }
  if (n["offset"]) d.offset = r.number(n["offset"], "offset");
  if (n["gear_ratio"]) {
    d.gear_ratio = r.number(n["gear_ratio"], "gear_ratio");
    if (d.gear_ratio <= 0) r.fail(n["gear_ratio"], "gear_ratio must be > 0");
  }
  if (n["lead_m_per_rev"]) {
    d.lead_m_per_rev = r.number(n["lead_m_per_rev"], "lead_m_per_rev");
    if (d.lead_m_per_rev <= 0) r.fail(n["lead_m_per_rev"], "lead_m_per_rev must be > 0");
  }
  if (n["max_current"]) {
    d.max_current = r.number(n["max_current"], "max_current");
    // The MX-106's Current Limit tops out at 2047 × 3.36 mA.
    if (!(d.max_current > 0 && d.max_current <= 2047 * 0.00336))
      r.fail(n["max_current"], "max_current must be in (0, 6.88] A");
  }
  return d;
}

}  // namespace

BusLayout load_bus_layout(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw BusLayoutError(path + ": cannot open bus layout");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw BusLayoutError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  Reader r(path);
  if (!root.IsMap()) throw BusLayoutError(path + ": a bus layout is a map {baud, devices}");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key == "base")
      r.fail(kv.first,
             "unknown key 'base': the wheel base is the robot description's (urdf_file, "
             "params/mavi.urdf), not the bus layout's");
    if (key != "baud" && key != "devices") {
      r.fail(kv.first, "unknown key '" + key + "' (allowed: baud, devices)");
    }
  }
  BusLayout layout;
  layout.source = path;
  if (root["baud"]) {
    const long baud = r.get<long>(root["baud"], "baud", "an integer");
    if (baud < 9600 || baud > 4'500'000)
      r.fail(root["baud"], "baud " + std::to_string(baud) + " outside [9600, 4500000]");
    layout.baud = static_cast<std::uint32_t>(baud);
  }
  if (!root["devices"] || !root["devices"].IsSequence()) r.fail(root, "needs devices: [...]");
  std::set<int> ids;
  std::set<std::string> roles;
  for (const auto& n : root["devices"]) {
    DeviceSpec d = read_device(r, n);
    if (!ids.insert(d.id).second) r.fail(n["id"], "ID " + std::to_string(d.id) + " is used twice");
    if (!roles.insert(d.role).second) r.fail(n["role"], "role " + d.role + " is used twice");
    layout.devices.push_back(std::move(d));
  }
  return layout;
}

}  // namespace mavi::dcm
