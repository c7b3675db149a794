#pragma once
// The frame ids a message names, read from its type's shape (C++20 requires-expressions on the
// fastddsgen accessors), so that no list of message types has to be kept beside the IDL: the
// header's frame_id, a child_frame_id (nav_msgs/Odometry, TransformStamped), and those of the
// stamped elements it carries in `transforms` (tf2_msgs/TFMessage) or `poses` (nav_msgs/Path),
// the only sequences of stamped messages among the ROS 2 messages MAVI uses. Empty ids are kept:
// the caller decides what an empty one means (joint_states has none, by convention).
#include <string>
#include <vector>

namespace mavi {

template <class T>
void collect_frame_ids(const T& message, std::vector<std::string>& out) {
  if constexpr (requires { message.header().frame_id(); })
    out.push_back(message.header().frame_id());
  if constexpr (requires { message.child_frame_id(); }) out.push_back(message.child_frame_id());
  if constexpr (requires { message.transforms().begin(); })
    for (const auto& element : message.transforms()) collect_frame_ids(element, out);
  if constexpr (requires { message.poses().begin()->header(); })
    for (const auto& element : message.poses()) collect_frame_ids(element, out);
}

}  // namespace mavi
