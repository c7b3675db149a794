#pragma once
// Writes a runtime time point into a std_msgs/Header (or builtin_interfaces/Time) as ROS 2 does:
// seconds and nanoseconds since the clock's epoch. A template, so this header needs no message
// type.
#include <cstdint>
#include <string>

#include "mavi/runtime/time.hpp"

namespace mavi {

template <class StampMessage>
void write_time(StampMessage& stamp, Time t) {
  const std::int64_t ns = to_ns(t);
  stamp.sec(static_cast<std::int32_t>(ns / 1'000'000'000));
  stamp.nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
}

template <class HeaderMessage>
void stamp(HeaderMessage& header, Time t, const std::string& frame_id) {
  write_time(header.stamp(), t);
  header.frame_id(frame_id);
}

}  // namespace mavi
