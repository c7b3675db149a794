#pragma once
// The station's JSON messages to the page (PROTOCOL.md "Station -> page (JSON)"), made from the
// robot's messages: one function per message type, the text ready to send. Apart from the
// component so that it stays about topics and pages, and nlohmann::json stays in .cpp files.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "diagnostic_msgs/msg/DiagnosticArray.hpp"
#include "mavi/station/control_message.hpp"
#include "mavi/station/driver_lease.hpp"
#include "mavi/station/haptic_cues.hpp"
#include "mavi/station/path_progress.hpp"
#include "mavi/station/proximity.hpp"
#include "mavi/station/scan_points.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/PtruState.hpp"

namespace mavi::station {

struct WelcomeInfo {
  ClientId client;
  double now;
  std::vector<std::string> named_poses, streams;
  ControlLimits limits;
};

std::string welcome_json(const WelcomeInfo& w);
std::string control_json(const std::optional<ClientId>& driver, ClientId you,
                         const std::set<ClientId>& clients);
std::string error_json(const std::optional<std::string>& for_type, const std::string& reason);
std::string time_json(double t0, double t1);
std::string pose_json(const Pose2D& pose, double stamp);
std::string scan_json(const std::vector<double>& points, double stamp);
std::string plan_json(const std::vector<PathPoint>& points);
std::string goal_json(const std::optional<Pose2D>& goal);
std::string nav_json(const std::string& status, const std::optional<double>& distance_left);
std::string arm_json(const mavi_msgs::msg::ArmStatus& m);
std::string wrench_json(double fx, double fy, double fz, double tx, double ty, double tz);
std::string gripper_json(const std::string& name, const mavi_msgs::msg::GripperState& m);
std::string ptru_json(const mavi_msgs::msg::PtruState& m);
std::string proximity_json(const ProximitySectors& sectors, const std::string& state);
std::string estop_json(bool engaged);
std::string haptic_json(const HapticCue& cue);

struct StationCounters {
  std::uint64_t rejected_messages = 0;
  std::size_t clients = 0;
};
// `devices`: the newest status of each device name seen on diagnostics.
std::string diagnostics_json(const std::vector<diagnostic_msgs::msg::DiagnosticStatus>& devices,
                             const std::optional<double>& battery_v,
                             const StationCounters& station);
// The battery's voltage as the bus's servos measure it: the median of their voltage_v values
// (they hang on the battery directly); nullopt when none reports one.
std::optional<double> battery_voltage(
    const std::vector<diagnostic_msgs::msg::DiagnosticStatus>& devices);

// The metadata of a binary frame.
std::string video_meta_json(const std::string& stream, double stamp, std::uint64_t seq, int width,
                            int height);
std::string map_meta_json(int width, int height, double resolution, const Pose2D& origin,
                          double stamp);

}  // namespace mavi::station
