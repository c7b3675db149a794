#include "mavi/robot/frame_transforms.hpp"

#include <cmath>

namespace mavi::robot {

std::vector<FrameTransform> fixed_frame_transforms(const RobotDescription& description) {
  std::vector<FrameTransform> out;
  for (const Joint& j : description.joints())
    if (!j.movable()) out.push_back({j.parent, j.child, j.origin});
  return out;
}

JointStateTransforms joint_state_transforms(const RobotDescription& description,
                                            const std::vector<std::string>& names,
                                            const std::vector<double>& positions) {
  JointStateTransforms out;
  if (names.size() != positions.size()) {
    out.invalid = true;
    return out;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Joint* j = description.find_joint(names[i]);
    if (!j || !j->movable()) {
      ++out.unknown;
      continue;
    }
    if (!std::isfinite(positions[i])) {
      ++out.non_finite;
      continue;
    }
    out.transforms.push_back({j->parent, j->child, j->transform(positions[i])});
  }
  return out;
}

}  // namespace mavi::robot
