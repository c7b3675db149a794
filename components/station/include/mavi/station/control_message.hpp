#pragma once
// One control message from the page (a WebSocket text frame), parsed and checked against
// PROTOCOL.md "Page -> station" into a typed command, or refused with a reason in words. Pure: the
// limits, the names it accepts and the station's clock come in a ParseContext.
//
// Refused, as the protocol lists: a frame over 64 KiB, bad JSON, a non-object, a missing or
// non-string `type`, an unknown type, a missing field, a field of the wrong JSON type (a number as
// a string, a bool as 0/1), an unknown extra field (a typo in a key must not pass silently), NaN
// or Inf (which JSON cannot spell: as a string, or as a number too large for a double), and a value
// out of its range. A refused message moves nothing: the caller sends the error reply and counts
// it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace mavi::station {

inline constexpr std::size_t kMaxControlBytes = 64 * 1024;

struct ControlLimits {
  double max_linear_speed = 0.5;       // m/s, each of drive's |vx|, |vy|
  double max_angular_speed = 1.0;      // rad/s, drive's |wz|
  double max_arm_linear_speed = 0.15;  // m/s, each of arm_twist's |vx|, |vy|, |vz|
  double max_arm_angular_speed = 0.8;  // rad/s, each of arm_twist's |wx|, |wy|, |wz|
  double max_gripper_force = 40;       // N
};

struct ParseContext {
  ControlLimits limits;
  std::vector<std::string> streams;      // the video streams offered (headset/left, ...)
  std::vector<std::string> named_poses;  // the names arm_named accepts
  double now = 0;                        // station clock, s: head's stamp must be within 2 s
};

struct TimeSync {
  double t0;  // page clock
};
struct VideoSelect {
  std::vector<std::string> streams;  // 0-2, no repeats
};
struct Painted {
  std::string stream;
  double stamp, paint;  // paint - stamp in [-1, 10] s
};
struct Drive {
  double vx, vy, wz;
};
struct ArmTwist {
  double vx, vy, vz, wx, wy, wz;
};
struct ArmPoseGoal {
  double x, y, z, roll, pitch, yaw;  // base_link; |x|,|y|,|z| <= 2 m, angles within ±2π
};
struct ArmNamed {
  std::string name;
};
struct GripperAction {
  std::string gripper;  // gripper or base_gripper
  bool close;
  double force;  // N; 0: the gripper's default
};
struct HeadOrientation {
  double qw, qx, qy, qz;  // renormalized (it came within 1 % of unit length)
  double stamp;
};
struct NavGoal {
  double x, y, yaw;
};
struct NavCancel {};
struct Estop {
  bool engaged;
};
struct ControlRequest {
  enum class Action { kTake, kRelease, kHandOver };
  Action action;
  std::int64_t to = -1;  // hand_over's client id
};

using ControlCommand =
    std::variant<TimeSync, VideoSelect, Painted, Drive, ArmTwist, ArmPoseGoal, ArmNamed,
                 GripperAction, HeadOrientation, NavGoal, NavCancel, Estop, ControlRequest>;

struct ParseResult {
  std::optional<ControlCommand> command;  // set when the message is valid
  std::optional<std::string> type;  // its `type`, when it had a string one (the reply's `for`)
  std::string reason;               // when refused: why, in words
  bool ok() const { return command.has_value(); }
};

ParseResult parse_control_message(std::string_view text, const ParseContext& context);

// The protocol's name of the command's type ("drive", ...).
const char* type_name(const ControlCommand& command);

// Whether only the driver may send it: everything that moves the robot, and the release of the
// emergency stop (engaging it is anyone's right).
bool needs_driver(const ControlCommand& command);

}  // namespace mavi::station
