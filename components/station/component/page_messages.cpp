#include "page_messages.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace mavi::station {
namespace {

using nlohmann::json;

// Text that came from the robot may hold bytes that are not UTF-8: replaced, never a throw.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json limits_json(const ControlLimits& l) {
  return {{"max_linear_speed", l.max_linear_speed},
          {"max_angular_speed", l.max_angular_speed},
          {"max_arm_linear_speed", l.max_arm_linear_speed},
          {"max_arm_angular_speed", l.max_arm_angular_speed},
          {"max_gripper_force", l.max_gripper_force}};
}

}  // namespace

std::string welcome_json(const WelcomeInfo& w) {
  return dump({{"type", "welcome"},
               {"client", w.client},
               {"now", w.now},
               {"named_poses", w.named_poses},
               {"limits", limits_json(w.limits)},
               {"streams", w.streams}});
}

std::string control_json(const std::optional<ClientId>& driver, ClientId you,
                         const std::set<ClientId>& clients) {
  return dump({{"type", "control"},
               {"driver", driver ? json(*driver) : json(nullptr)},
               {"you", you},
               {"clients", std::vector<ClientId>(clients.begin(), clients.end())}});
}

std::string error_json(const std::optional<std::string>& for_type, const std::string& reason) {
  return dump(
      {{"type", "error"}, {"for", for_type ? json(*for_type) : json(nullptr)}, {"reason", reason}});
}

std::string time_json(double t0, double t1) {
  return dump({{"type", "time"}, {"t0", t0}, {"t1", t1}});
}

std::string pose_json(const Pose2D& pose, double stamp) {
  return dump(
      {{"type", "pose"}, {"x", pose.x}, {"y", pose.y}, {"yaw", pose.yaw}, {"stamp", stamp}});
}

std::string scan_json(const std::vector<double>& points, double stamp) {
  return dump({{"type", "scan"}, {"points", points}, {"stamp", stamp}});
}

std::string plan_json(const std::vector<PathPoint>& points) {
  std::vector<double> flat;
  flat.reserve(points.size() * 2);
  for (const PathPoint& p : points) {
    flat.push_back(std::round(p.x * 100) / 100);
    flat.push_back(std::round(p.y * 100) / 100);
  }
  return dump({{"type", "plan"}, {"points", flat}});
}

std::string goal_json(const std::optional<Pose2D>& goal) {
  if (!goal) return dump({{"type", "goal"}, {"x", nullptr}, {"y", nullptr}, {"yaw", nullptr}});
  return dump({{"type", "goal"}, {"x", goal->x}, {"y", goal->y}, {"yaw", goal->yaw}});
}

std::string nav_json(const std::string& status, const std::optional<double>& distance_left) {
  return dump({{"type", "nav"},
               {"status", status},
               {"distance_left", distance_left ? json(*distance_left) : json(nullptr)}});
}

std::string arm_json(const mavi_msgs::msg::ArmStatus& m) {
  return dump({{"type", "arm"},
               {"state", m.state()},
               {"goal", m.goal()},
               {"goal_id", m.goal_id()},
               {"progress", number_or_null(m.progress())},
               {"result", m.result()},
               {"reason", m.reason()}});
}

std::string wrench_json(double fx, double fy, double fz, double tx, double ty, double tz) {
  return dump({{"type", "wrench"},
               {"fx", number_or_null(fx)},
               {"fy", number_or_null(fy)},
               {"fz", number_or_null(fz)},
               {"tx", number_or_null(tx)},
               {"ty", number_or_null(ty)},
               {"tz", number_or_null(tz)}});
}

std::string gripper_json(const std::string& name, const mavi_msgs::msg::GripperState& m) {
  return dump({{"type", "gripper"},
               {"name", name},
               {"state", m.state()},
               {"width", number_or_null(m.width())},
               {"force", number_or_null(m.force())},
               {"grasped", m.grasped()},
               {"object_width", number_or_null(m.object_width())}});
}

std::string ptru_json(const mavi_msgs::msg::PtruState& m) {
  return dump({{"type", "ptru"},
               {"pan", number_or_null(m.pan())},
               {"tilt", number_or_null(m.tilt())},
               {"roll", number_or_null(m.roll())},
               {"view_error", number_or_null(m.view_error())},
               {"downlink_latency", number_or_null(m.downlink_latency())}});
}

std::string proximity_json(const ProximitySectors& sectors, const std::string& state) {
  json list = json::array();
  for (const auto& s : sectors)
    list.push_back(s ? json(std::round(*s * 100) / 100) : json(nullptr));
  return dump({{"type", "proximity"}, {"sectors", list}, {"state", state}});
}

std::string estop_json(bool engaged) { return dump({{"type", "estop"}, {"engaged", engaged}}); }

std::string haptic_json(const HapticCue& cue) {
  return dump({{"type", "haptic"},
               {"cue", cue.cue},
               {"strength", cue.strength},
               {"duration_ms", cue.duration_ms}});
}

std::optional<double> battery_voltage(
    const std::vector<diagnostic_msgs::msg::DiagnosticStatus>& devices) {
  std::vector<double> volts;
  for (const auto& d : devices)
    for (const auto& kv : d.values())
      if (kv.key() == "voltage_v") {
        char* end = nullptr;
        const double v = std::strtod(kv.value().c_str(), &end);
        if (end != kv.value().c_str() && std::isfinite(v)) volts.push_back(v);
      }
  if (volts.empty()) return std::nullopt;
  std::sort(volts.begin(), volts.end());
  const std::size_t n = volts.size();
  return n % 2 ? volts[n / 2] : (volts[n / 2 - 1] + volts[n / 2]) / 2;
}

std::string diagnostics_json(const std::vector<diagnostic_msgs::msg::DiagnosticStatus>& devices,
                             const std::optional<double>& battery_v,
                             const StationCounters& station) {
  json list = json::array();
  for (const auto& d : devices) {
    json values = json::object();
    for (const auto& kv : d.values()) values[kv.key()] = kv.value();
    list.push_back({{"name", d.name()},
                    {"level", static_cast<int>(d.level())},
                    {"message", d.message()},
                    {"values", values}});
  }
  return dump({{"type", "diagnostics"},
               {"devices", list},
               {"battery_v", battery_v ? json(*battery_v) : json(nullptr)},
               {"station",
                {{"rejected_messages", station.rejected_messages}, {"clients", station.clients}}}});
}

std::string video_meta_json(const std::string& stream, double stamp, std::uint64_t seq, int width,
                            int height) {
  return dump(
      {{"stream", stream}, {"stamp", stamp}, {"seq", seq}, {"width", width}, {"height", height}});
}

std::string map_meta_json(int width, int height, double resolution, const Pose2D& origin,
                          double stamp) {
  return dump({{"width", width},
               {"height", height},
               {"resolution", resolution},
               {"origin", {origin.x, origin.y, origin.yaw}},
               {"stamp", stamp}});
}

}  // namespace mavi::station
