#pragma once
// What the robot state publisher publishes, as plain data (no middleware): the description's fixed
// joints as parent -> child transforms (for tf_static), and its movable joints at the positions of
// a joint_states (for tf). mavi::RobotStatePublisher (component/) only turns these into messages.
//
// As ROS 2's robot_state_publisher: a joint_states may name only some joints (each servo's reading
// is published only when it is fresh), and those are what is published; a name the description
// does not have as a movable joint is ignored; a NaN or infinite position is skipped (a transform
// of NaNs would poison every lookup through it); a message whose names and positions differ in
// number is ignored whole, since which position belongs to which joint is then unknown.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mavi/robot/robot_description.hpp"

namespace mavi::robot {

struct FrameTransform {
  std::string parent, child;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // the child frame in the parent
};

// Every fixed joint, in the description's joint order.
std::vector<FrameTransform> fixed_frame_transforms(const RobotDescription& description);

struct JointStateTransforms {
  std::vector<FrameTransform> transforms;  // in the order of the names
  std::size_t non_finite = 0;              // joints skipped for a NaN or infinite position
  std::size_t unknown = 0;                 // names that are no movable joint here, ignored
  bool invalid = false;                    // names and positions differ in number: nothing taken
};

// The movable joints among `names`, each at the position of the same index.
JointStateTransforms joint_state_transforms(const RobotDescription& description,
                                            const std::vector<std::string>& names,
                                            const std::vector<double>& positions);

}  // namespace mavi::robot
