#pragma once
// Maps a generated message type to its Fast DDS type support and its ROS 2 name. Specialized for
// every message by the header that CMake generates next to fastddsgen's output: include
// "geometry_msgs/msg/Twist.hpp" (not Twist.h) to get the message together with its traits.
namespace mavi {

template <class T>
struct MessageTraits;  // { using PubSubType = ...; static constexpr const char* kName =
                       // "pkg/msg/T"; }

}  // namespace mavi
