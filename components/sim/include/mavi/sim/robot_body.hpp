#pragma once
// The simulated robot's body, from the robot description (params/mavi.urdf): the simulator builds
// MAVI from the same file as every component that runs on it, so a change there (a wheel, a
// sensor's mount) changes the simulated robot and its software together.
//
//   wheels       the Mecanum wheel base (radius, lx, ly, the four wheel joints), as derived by
//                robot::RobotDescription::wheel_base();
//   footprint    base_link's collision box seen from above: what collides with the world;
//   lidar        the planar mount of frame `laser` (the RPLIDAR's 0° along its x);
//   ultrasonics  the planar mounts of frames ultrasonic_<n>, n = 0, 1, ..., each looking along x;
//   head         the PTRU, the three joints from base_link to head_link: pan about z, tilt about
//                the panned y, roll about the tilted x, all through the pan joint's origin (the
//                head offset; tilt and roll add no offset), as stereo_renderer.hpp's head_pose()
//                and the PTRU's mapping stack them;
//   baseline     the stereo pair: stereo_left and stereo_right on head_link at (0, ±baseline/2, 0),
//                unrotated, as the renderer places its two cameras;
//   IMUs         body_imu_link on base_link and head_imu_link on head_link, unrotated (the
//                simulated modules report in their parent's axes); the body IMU's position in the
//                plane is its lever arm (a turning base accelerates it).
// Anything the simulation cannot represent is an error naming the file and the frame or joint.
#include <array>
#include <string>
#include <vector>

#include "mavi/robot/robot_description.hpp"

namespace mavi::sim {

struct RobotBody {
  robot::WheelBase wheels;
  robot::Footprint footprint;
  robot::PlanarMount lidar;
  std::vector<robot::PlanarMount> ultrasonics;  // by n
  std::array<std::string, 3> head_joints;       // pan, tilt, roll
  std::array<double, 3> head_offset{};          // m, the pan joint's origin in base_link
  double baseline = 0;                          // m
  double body_imu_x = 0, body_imu_y = 0;        // m, in base_link
};

// Throws robot::RobotDescriptionError naming the file and what does not fit.
RobotBody robot_body(const robot::RobotDescription& robot);

}  // namespace mavi::sim
