#pragma once
// mavi::OperatorStation's topics, declared once (port.hpp): they create the endpoints (the
// component's .cpp) and describe() lists them (operator_station_description.cpp). Only the
// component's own files include this.
#include <string>
#include <vector>

#include "diagnostic_msgs/msg/DiagnosticArray.hpp"
#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.hpp"
#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "geometry_msgs/msg/WrenchStamped.hpp"
#include "mavi/runtime/port.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/PtruState.hpp"
#include "mavi_msgs/msg/ViewCapture.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "sensor_msgs/msg/Range.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/Float64.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::station::ports {
inline const auto kDrive = publishes<geometry_msgs::msg::Twist>(
    "cmd_vel/teleop", Qos::reliable(10), "20 Hz while the page drives",
    "drive; one zero when its stream stops");
inline const auto kArmTwist = publishes<geometry_msgs::msg::TwistStamped>(
    "arm/twist", Qos::reliable(10), "20 Hz while the page jogs",
    "arm_twist, base_link; one zero when its stream stops");
inline const auto kArmPose = publishes<geometry_msgs::msg::PoseStamped>(
    "arm/pose_goal", Qos::reliable(10), "on command", "arm_pose, arm_named: base_link");
inline const auto kGripperCommand = publishes<mavi_msgs::msg::GripperCommand>(
    "<gripper>/command", Qos::reliable(10), "on command", "gripper and base_gripper");
inline const auto kHmd = publishes<geometry_msgs::msg::QuaternionStamped>(
    "hmd/orientation", Qos::sensor_data(), "as the page sends (60-90 Hz in XR)",
    "head: the user's head in base_link, stamped at measurement");
inline const auto kGoalOut = publishes<geometry_msgs::msg::PoseStamped>(
    "goal_pose", Qos::reliable(10), "on command", "goal: in map");
inline const auto kCancel = publishes<std_msgs::msg::Bool>("navigation/cancel", Qos::reliable(10),
                                                           "on command", "cancel: true");
// The emergency stop. Until the robot side declares the topic once (it obeys it in
// mavi::Locomotion, mavi::Manipulator, mavi::Ptru and mavi::Navigator), it is declared here as
// the issue gives it: std_msgs/Bool, reliable, transient-local, depth 1.
inline const auto kEstopOut = publishes<std_msgs::msg::Bool>(
    "estop", Qos::latched(1), "on command", "latched: true from any page, false from the driver");
inline const auto kDownlink = publishes<std_msgs::msg::Float64>(
    "headset/downlink_latency", Qos::reliable(5), "1 Hz while the driver's page paints video",
    "capture to paint, s: the median of the last second");

inline const auto kMap = subscribes<nav_msgs::msg::OccupancyGrid>("map", Qos::latched(1), "latched",
                                                                  "drawn on the page");
inline const auto kPose = subscribes<geometry_msgs::msg::PoseWithCovarianceStamped>(
    "pose", Qos::reliable(10), "per scan processed", "base_link in map");
inline const auto kScan =
    subscribes<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data(), "10 Hz", "drawn in map");
inline const auto kTfStatic = subscribes<tf2_msgs::msg::TFMessage>(
    "tf_static", Qos::latched(10), "latched", "base_link -> the scan's frame");
inline const auto kPlan =
    subscribes<nav_msgs::msg::Path>("plan", Qos::latched(1), "per plan", "drawn; distance left");
inline const auto kNavStatus =
    subscribes<std_msgs::msg::String>("navigation/status", Qos::latched(1), "on change", "shown");
inline const auto kGoalIn = subscribes<geometry_msgs::msg::PoseStamped>(
    "goal_pose", Qos::reliable(10), "any", "every goal, from any source, drawn");
inline const auto kArmStatus = subscribes<mavi_msgs::msg::ArmStatus>(
    "arm/status", Qos::latched(1), "on change, 10 Hz moving", "shown");
inline const auto kWrench = subscribes<geometry_msgs::msg::WrenchStamped>(
    "arm/wrench", Qos::sensor_data(), "100 Hz", "the arrow at the tool; the contact cue");
inline const auto kGripperState = subscribes<mavi_msgs::msg::GripperState>(
    "<gripper>/state", Qos::latched(1), "on change, 10 Hz", "gripper and base_gripper; grasp cue");
inline const auto kPtru = subscribes<mavi_msgs::msg::PtruState>(
    "ptru/state", Qos::sensor_data(), "100 Hz", "the head's angles, shown");
inline const auto kRange = subscribes<sensor_msgs::msg::Range>(
    "range/ultrasonic_<n>", Qos::sensor_data(), "25 Hz each",
    "the proximity ring, for each ultrasonic_<n> of the robot description");
inline const auto kCollisionState = subscribes<std_msgs::msg::String>(
    "collision_monitor/state", Qos::latched(1), "on change", "shown; the slow cue");
inline const auto kDiagnostics = subscribes<diagnostic_msgs::msg::DiagnosticArray>(
    "diagnostics", Qos::reliable(10), "1 Hz per process", "the state panel");
inline const auto kEstopIn = subscribes<std_msgs::msg::Bool>("estop", Qos::latched(1), "on change",
                                                             "shown, from any source");
inline const auto kViewCapture =
    subscribes<mavi_msgs::msg::ViewCapture>("headset/view_capture", Qos::reliable(10),
                                            "per view pair", "each headset view's capture stamp");
inline const auto kVideo =
    subscribes<sensor_msgs::msg::Image>("<stream>/image_raw", Qos::sensor_data(), "30 Hz",
                                        "headset/{left,right}, stereo/{left,right}: rgb8")
        .when("once a page watches that stream");

// The video streams the pages may watch, in the protocol's names; each is <name>/image_raw.

inline const std::vector<std::string> kStreams = {"headset/left", "headset/right", "stereo/left",
                                                  "stereo/right"};

}  // namespace mavi::station::ports
