#include "mavi/robot/transform_tree.hpp"

namespace mavi::robot {

TransformTree::SetResult TransformTree::set(const std::string& parent, const std::string& child,
                                            const Eigen::Isometry3d& parent_to_child) {
  if (parent.empty() || child.empty() || parent == child || !parent_to_child.matrix().allFinite())
    return SetResult::kRejected;
  // A loop: the child is already above the parent.
  std::string at = parent;
  for (std::size_t steps = 0; steps <= links_.size(); ++steps) {
    const auto it = links_.find(at);
    if (it == links_.end()) break;
    at = it->second.parent;
    if (at == child) return SetResult::kRejected;
  }
  frames_.insert(parent);
  frames_.insert(child);
  const auto it = links_.find(child);
  if (it == links_.end()) {
    links_.emplace(child, Link{parent, parent_to_child});
    return SetResult::kAdded;
  }
  const bool same_parent = it->second.parent == parent;
  it->second = Link{parent, parent_to_child};
  return same_parent ? SetResult::kUpdated : SetResult::kReparented;
}

bool TransformTree::has_frame(const std::string& frame) const { return frames_.count(frame) > 0; }

std::optional<std::string> TransformTree::parent_of(const std::string& frame) const {
  const auto it = links_.find(frame);
  if (it == links_.end()) return std::nullopt;
  return it->second.parent;
}

std::vector<std::string> TransformTree::frames() const {
  return std::vector<std::string>(frames_.begin(), frames_.end());
}

std::pair<std::string, Eigen::Isometry3d> TransformTree::from_root(const std::string& frame) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  std::string at = frame;
  // set() refuses loops, so the walk ends at a root; the bound is a second guard.
  for (std::size_t steps = 0; steps <= links_.size(); ++steps) {
    const auto it = links_.find(at);
    if (it == links_.end()) break;
    t = it->second.transform * t;
    at = it->second.parent;
  }
  return {at, t};
}

std::optional<Eigen::Isometry3d> TransformTree::lookup(const std::string& target,
                                                       const std::string& frame) const {
  if (target == frame) return Eigen::Isometry3d::Identity();
  if (!has_frame(target) || !has_frame(frame)) return std::nullopt;
  const auto [frame_root, root_to_frame] = from_root(frame);
  const auto [target_root, root_to_target] = from_root(target);
  if (frame_root != target_root) return std::nullopt;
  return root_to_target.inverse() * root_to_frame;
}

}  // namespace mavi::robot
