#pragma once
// builtin_interfaces/Time to and from seconds (double) and std::chrono time points.
//
// The message holds sec (int32) and nanosec (uint32, always in [0, 10⁹)), as ROS 2 does: a time
// before the epoch has a negative sec and a positive nanosec, −0.25 s = {−1, 750000000}. The
// runtime's mavi::Time is a std::chrono::time_point (of its own clock tag), so the templates below
// take it, and any other time point, without this library depending on the runtime.
#include <chrono>
#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace mavi {

// sec + nanosec·10⁻⁹.
double seconds(const builtin_interfaces::msg::Time& t);

// Rounded to the nearest nanosecond. Throws std::out_of_range, naming the value, for a non-finite
// time or one outside what an int32 of seconds holds (before 1901 or after 2038 as a Unix time).
builtin_interfaces::msg::Time time_msg_from_seconds(double s);

// Nanoseconds since the epoch into the message (the same range check as above).
builtin_interfaces::msg::Time time_msg_from_nanoseconds(std::int64_t ns);

template <class Clock, class Duration>
builtin_interfaces::msg::Time to_time_msg(std::chrono::time_point<Clock, Duration> t) {
  return time_msg_from_nanoseconds(
      std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count());
}

// TimePoint: the std::chrono::time_point to make (mavi::Time, say); a coarser one than nanoseconds
// truncates toward zero as duration_cast does.
template <class TimePoint>
TimePoint time_point_from_msg(const builtin_interfaces::msg::Time& t) {
  const std::chrono::nanoseconds ns =
      std::chrono::seconds(t.sec()) + std::chrono::nanoseconds(t.nanosec());
  return TimePoint(std::chrono::duration_cast<typename TimePoint::duration>(ns));
}

}  // namespace mavi
