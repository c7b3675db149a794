#include "mavi/station/control_message.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <nlohmann/json.hpp>

namespace mavi::station {
namespace {

using nlohmann::json;

// Thrown inside the parser only: the reason of a refusal, caught at its top.
struct Refusal {
  std::string reason;
};

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

bool spells_non_finite(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.erase(0, 1);
  return s == "nan" || s == "inf" || s == "infinity";
}

// The fields of one object, each read once and checked; whatever is left unread is an unknown
// field.
class Fields {
 public:
  Fields(const json& object, std::initializer_list<const char*> allowed) : object_(object) {
    for (const auto& [key, value] : object.items()) {
      if (key == "type") continue;
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
          allowed.end())
        throw Refusal{"unknown field '" + key + "'"};
    }
  }

  const json& get(const char* name) const {
    const auto it = object_.find(name);
    if (it == object_.end()) throw Refusal{std::string("missing field '") + name + "'"};
    return *it;
  }

  double number(const char* name) const {
    const json& v = get(name);
    if (v.is_string() && spells_non_finite(v.get<std::string>()))
      throw Refusal{std::string("'") + name + "' is NaN or Inf"};
    if (!v.is_number()) throw Refusal{std::string("'") + name + "' must be a number"};
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw Refusal{std::string("'") + name + "' is NaN or Inf"};
    return d;
  }

  // |value| <= bound.
  double within(const char* name, double bound, const char* unit, const char* why = "") const {
    return in_range(name, -bound, bound, unit, why);
  }

  double in_range(const char* name, double lo, double hi, const char* unit,
                  const char* why = "") const {
    const double v = number(name);
    if (v < lo || v > hi)
      throw Refusal{std::string("'") + name + "' = " + number_text(v) + " is outside [" +
                    number_text(lo) + ", " + number_text(hi) + "] " + unit +
                    (*why ? std::string(" (") + why + ")" : std::string())};
    return v;
  }

  bool boolean(const char* name) const {
    const json& v = get(name);
    if (!v.is_boolean()) throw Refusal{std::string("'") + name + "' must be true or false"};
    return v.get<bool>();
  }

  std::string string(const char* name) const {
    const json& v = get(name);
    if (!v.is_string()) throw Refusal{std::string("'") + name + "' must be a string"};
    return v.get<std::string>();
  }

  std::string one_of(const char* name, const std::vector<std::string>& choices) const {
    const std::string v = string(name);
    if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      throw Refusal{std::string("'") + name + "' = '" + v +
                    "' is none of: " + (list.empty() ? std::string("(none configured)") : list)};
    }
    return v;
  }

  bool has(const char* name) const { return object_.contains(name); }

 private:
  const json& object_;
};

constexpr double kTwoPi = 2 * M_PI;

ControlCommand parse_typed(const std::string& type, const json& m, const ParseContext& c) {
  const ControlLimits& l = c.limits;
  if (type == "time") {
    Fields f(m, {"t0"});
    return TimeSync{f.number("t0")};
  }
  if (type == "video") {
    Fields f(m, {"streams"});
    const json& list = f.get("streams");
    if (!list.is_array()) throw Refusal{"'streams' must be a list of stream names"};
    if (list.size() > 2) throw Refusal{"'streams' names at most 2 streams"};
    VideoSelect v;
    for (const json& s : list) {
      if (!s.is_string()) throw Refusal{"'streams' must be a list of stream names"};
      const std::string name = s.get<std::string>();
      if (std::find(c.streams.begin(), c.streams.end(), name) == c.streams.end())
        throw Refusal{"no stream '" + name + "'"};
      if (std::find(v.streams.begin(), v.streams.end(), name) != v.streams.end())
        throw Refusal{"stream '" + name + "' named twice"};
      v.streams.push_back(name);
    }
    return v;
  }
  if (type == "painted") {
    Fields f(m, {"stream", "stamp", "paint"});
    Painted p{f.one_of("stream", c.streams), f.number("stamp"), f.number("paint")};
    const double latency = p.paint - p.stamp;
    if (latency < -1 || latency > 10)
      throw Refusal{"paint - stamp = " + number_text(latency) + " s is outside [-1, 10] s"};
    return p;
  }
  if (type == "drive") {
    Fields f(m, {"vx", "vy", "wz"});
    return Drive{f.within("vx", l.max_linear_speed, "m/s", "max_linear_speed"),
                 f.within("vy", l.max_linear_speed, "m/s", "max_linear_speed"),
                 f.within("wz", l.max_angular_speed, "rad/s", "max_angular_speed")};
  }
  if (type == "arm_twist") {
    Fields f(m, {"vx", "vy", "vz", "wx", "wy", "wz"});
    return ArmTwist{f.within("vx", l.max_arm_linear_speed, "m/s", "max_arm_linear_speed"),
                    f.within("vy", l.max_arm_linear_speed, "m/s", "max_arm_linear_speed"),
                    f.within("vz", l.max_arm_linear_speed, "m/s", "max_arm_linear_speed"),
                    f.within("wx", l.max_arm_angular_speed, "rad/s", "max_arm_angular_speed"),
                    f.within("wy", l.max_arm_angular_speed, "rad/s", "max_arm_angular_speed"),
                    f.within("wz", l.max_arm_angular_speed, "rad/s", "max_arm_angular_speed")};
  }
  if (type == "arm_pose") {
    Fields f(m, {"x", "y", "z", "roll", "pitch", "yaw"});
    return ArmPoseGoal{f.within("x", 2, "m"),
                       f.within("y", 2, "m"),
                       f.within("z", 2, "m"),
                       f.within("roll", kTwoPi, "rad"),
                       f.within("pitch", kTwoPi, "rad"),
                       f.within("yaw", kTwoPi, "rad")};
  }
  if (type == "arm_named") {
    Fields f(m, {"name"});
    return ArmNamed{f.one_of("name", c.named_poses)};
  }
  if (type == "gripper") {
    Fields f(m, {"gripper", "action", "force"});
    GripperAction g;
    g.gripper = f.one_of("gripper", {"gripper", "base_gripper"});
    g.close = f.one_of("action", {"open", "close"}) == "close";
    g.force = f.in_range("force", 0, l.max_gripper_force, "N", "max_gripper_force");
    return g;
  }
  if (type == "head") {
    Fields f(m, {"qw", "qx", "qy", "qz", "stamp"});
    HeadOrientation h{f.number("qw"), f.number("qx"), f.number("qy"), f.number("qz"),
                      f.number("stamp")};
    const double norm = std::sqrt(h.qw * h.qw + h.qx * h.qx + h.qy * h.qy + h.qz * h.qz);
    if (!(std::fabs(norm - 1) <= 0.01))
      throw Refusal{"the quaternion's length is " + number_text(norm) + ", not within 1 % of 1"};
    h.qw /= norm, h.qx /= norm, h.qy /= norm, h.qz /= norm;
    if (!(std::fabs(h.stamp - c.now) <= 2))
      throw Refusal{"'stamp' is " + number_text(h.stamp - c.now) +
                    " s from the station's now, more than 2 s (is the clock offset applied?)"};
    return h;
  }
  if (type == "goal") {
    Fields f(m, {"x", "y", "yaw"});
    return NavGoal{f.within("x", 1000, "m"), f.within("y", 1000, "m"),
                   f.within("yaw", kTwoPi, "rad")};
  }
  if (type == "cancel") {
    Fields f(m, {});
    return NavCancel{};
  }
  if (type == "estop") {
    Fields f(m, {"engaged"});
    return Estop{f.boolean("engaged")};
  }
  if (type == "control") {
    Fields f(m, {"action", "to"});
    const std::string action = f.one_of("action", {"take", "release", "hand_over"});
    ControlRequest r;
    if (action == "hand_over") {
      r.action = ControlRequest::Action::kHandOver;
      const json& to = f.get("to");
      if (!to.is_number_integer() || to.get<std::int64_t>() < 0)
        throw Refusal{"'to' must be a client id (an integer)"};
      r.to = to.get<std::int64_t>();
    } else {
      if (f.has("to")) throw Refusal{"'to' belongs to hand_over only"};
      r.action =
          action == "take" ? ControlRequest::Action::kTake : ControlRequest::Action::kRelease;
    }
    return r;
  }
  throw Refusal{"unknown type '" + type + "'"};
}

}  // namespace

ParseResult parse_control_message(std::string_view text, const ParseContext& context) {
  ParseResult r;
  if (text.size() > kMaxControlBytes) {
    r.reason = "the message is " + std::to_string(text.size()) + " bytes, over the 64 KiB limit";
    return r;
  }
  const json m = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (m.is_discarded()) {
    r.reason = "not JSON";
    return r;
  }
  if (!m.is_object()) {
    r.reason = "not a JSON object";
    return r;
  }
  const auto type = m.find("type");
  if (type == m.end() || !type->is_string()) {
    r.reason = "no string 'type'";
    return r;
  }
  r.type = type->get<std::string>();
  try {
    r.command = parse_typed(*r.type, m, context);
  } catch (const Refusal& refusal) {
    r.reason = refusal.reason;
  }
  return r;
}

const char* type_name(const ControlCommand& command) {
  static constexpr const char* kNames[] = {"time",     "video",     "painted", "drive", "arm_twist",
                                           "arm_pose", "arm_named", "gripper", "head",  "goal",
                                           "cancel",   "estop",     "control"};
  static_assert(std::size(kNames) == std::variant_size_v<ControlCommand>);
  return kNames[command.index()];
}

bool needs_driver(const ControlCommand& command) {
  if (const auto* e = std::get_if<Estop>(&command)) return !e->engaged;
  return std::holds_alternative<Drive>(command) || std::holds_alternative<ArmTwist>(command) ||
         std::holds_alternative<ArmPoseGoal>(command) ||
         std::holds_alternative<ArmNamed>(command) ||
         std::holds_alternative<GripperAction>(command) ||
         std::holds_alternative<HeadOrientation>(command) ||
         std::holds_alternative<NavGoal>(command) || std::holds_alternative<NavCancel>(command);
}

}  // namespace mavi::station
