#pragma once
// The arm's named poses the page offers (`arm_named`): params/station.yaml, read strictly (an
// unknown key, a missing or non-finite value, a name given twice is an error naming the file).
#include <string>
#include <vector>

namespace mavi::station {

struct NamedPose {
  std::string name;
  double x, y, z;           // the tool point, m, base_link
  double roll, pitch, yaw;  // rad, as arm/pose_goal reads them (positive pitch lifts the tool)
};

// The file's `named_poses:` list. Throws std::runtime_error naming the file and what is wrong.
std::vector<NamedPose> load_named_poses(const std::string& file);

// The orientation of arm/pose_goal for roll, pitch, yaw: R = Rz(yaw) · Ry(−pitch) · Rx(roll), as
// the manipulator reads it (tool_frame.hpp) and mavi_arm sends it. {w, x, y, z}.
struct Quaternion {
  double w, x, y, z;
};
Quaternion tool_orientation(double roll, double pitch, double yaw);

}  // namespace mavi::station
