#pragma once
// A tree of frames as tf keeps one, reduced to what the consumers here need (no middleware, Eigen
// only): each frame's latest transform from its one parent, and the transform between any two
// frames of one tree, composed up from both to their root. No history is kept: for the fixed
// mounts on tf_static, and for telling which frames are connected, the latest is all there is.
//
// Why a tree and not "the transform whose parent is base_link": the robot state publisher puts
// every fixed joint on tf_static, twenty children of base_link and more below other links, so a
// sensor's mount is the transform from base_link to the frame its messages name, through whatever
// frames lie between.
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace mavi::robot {

class TransformTree {
 public:
  enum class SetResult {
    kAdded,       // a new link
    kUpdated,     // the child's transform from the same parent, replaced
    kReparented,  // the child had another parent (tf would flip between the two): replaced
    kRejected,    // an empty name, a frame its own parent, a non-finite transform, or a loop
  };
  // parent -> child: the child frame's pose in the parent.
  SetResult set(const std::string& parent, const std::string& child,
                const Eigen::Isometry3d& parent_to_child);

  bool has_frame(const std::string& frame) const;  // as a parent or a child
  std::optional<std::string> parent_of(const std::string& frame) const;
  std::vector<std::string> frames() const;  // sorted

  // The pose of `frame` in `target` (target -> frame); nullopt when either is unknown or they are
  // not in one tree. A frame in itself is the identity, known or not.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target,
                                          const std::string& frame) const;

 private:
  struct Link {
    std::string parent;
    Eigen::Isometry3d transform;
  };
  // root -> frame and the root's name, walking up.
  std::pair<std::string, Eigen::Isometry3d> from_root(const std::string& frame) const;

  std::map<std::string, Link> links_;  // child -> the link from its parent
  std::set<std::string> frames_;       // every name seen, roots included
};

// Every transform of a tf2_msgs/TFMessage (or anything with transforms() of TransformStamped) into
// the tree; a template, so that this library needs no message types. A quaternion far from unit
// length (outside [0.9, 1.1], a typo rather than rounding) is rejected, a near-unit one normalized.
// Returns how many were rejected.
template <class TFMessage>
std::size_t add_transforms(TransformTree& tree, const TFMessage& message) {
  std::size_t rejected = 0;
  for (const auto& t : message.transforms()) {
    const auto& p = t.transform().translation();
    const auto& r = t.transform().rotation();
    const Eigen::Quaterniond q(r.w(), r.x(), r.y(), r.z());
    const double n = q.norm();
    if (!(n >= 0.9 && n <= 1.1)) {  // NaN fails too
      ++rejected;
      continue;
    }
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
    if (tree.set(t.header().frame_id(), t.child_frame_id(), pose) ==
        TransformTree::SetResult::kRejected)
      ++rejected;
  }
  return rejected;
}

}  // namespace mavi::robot
