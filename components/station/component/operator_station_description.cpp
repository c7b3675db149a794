// mavi::OperatorStation's description: its parameters and topics, for the registry and --describe.
#include "operator_station_component.hpp"

namespace mavi::station {

using namespace ports;

ComponentDescription OperatorStationComponent::describe() {
  ComponentDescription d;
  d.summary =
      "the operator's station: serves the web page and bridges it to the robot (video, drive, "
      "navigate, arm, head, proximity, haptics, emergency stop)";
  d.parameters
      .declare("address", "127.0.0.1",
               {.description = "where to listen (0.0.0.0: every interface; the token guards it)"})
      .declare("port", 8080, {.description = "TCP port; 0: any free one", .min = 0, .max = 65535})
      .declare("token", "",
               {.description = "the access token (at least 16 characters); empty: 128 random bits"})
      .declare("web_root", MAVI_STATION_WEB_ROOT,
               {.description = "the page's files (relative: looked up as params files are)"})
      .declare("named_poses", "station.yaml",
               {.description = "a file with the arm's named poses (arm_named)"})
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the footprint and the ultrasonic mounts"})
      .declare("max_linear_speed", 0.5,
               {.unit = "m/s", .description = "drive: each of |vx|, |vy|", .min = 0, .max = 5})
      .declare("max_angular_speed", 1.5,
               {.unit = "rad/s", .description = "drive: |wz|", .min = 0, .max = 10})
      .declare(
          "max_arm_linear_speed", 0.2,
          {.unit = "m/s", .description = "arm_twist: each of |vx|, |vy|, |vz|", .min = 0, .max = 2})
      .declare("max_arm_angular_speed", 1.0,
               {.unit = "rad/s",
                .description = "arm_twist: each of |wx|, |wy|, |wz|",
                .min = 0,
                .max = 10})
      .declare("max_gripper_force", 40.0,
               {.unit = "N",
                .description = "gripper: the force a page may ask for",
                .min = 0,
                .max = 200})
      .declare("command_timeout_s", 0.25,
               {.unit = "s",
                .description = "drive and arm_twist: silence this long publishes one zero",
                .min = 0.05,
                .max = 5})
      .declare("jpeg_quality", 80, {.description = "of the video", .min = 1, .max = 100})
      .declare("contact_force_n", 5.0,
               {.unit = "N",
                .description = "the contact cue: the force at the tool above this",
                .min = 0.1,
                .max = 500});
  d.topics = {kDrive.describe(),        kArmTwist.describe(),
              kArmPose.describe(),      kGripperCommand.describe(),
              kHmd.describe(),          kGoalOut.describe(),
              kCancel.describe(),       kEstopOut.describe(),
              kDownlink.describe(),     kMap.describe(),
              kPose.describe(),         kScan.describe(),
              kTfStatic.describe(),     kPlan.describe(),
              kNavStatus.describe(),    kGoalIn.describe(),
              kArmStatus.describe(),    kWrench.describe(),
              kGripperState.describe(), kPtru.describe(),
              kRange.describe(),        kCollisionState.describe(),
              kDiagnostics.describe(),  kEstopIn.describe(),
              kViewCapture.describe(),  kVideo.describe()};
  return d;
}

}  // namespace mavi::station
