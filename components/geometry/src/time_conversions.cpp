#include "mavi/geometry/time_conversions.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mavi {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::string describe(double s) {
  // std::to_string prints 6 decimals, which is what a stamp error needs.
  return std::to_string(s) + " s";
}

}  // namespace

double seconds(const builtin_interfaces::msg::Time& t) { return t.sec() + t.nanosec() * 1e-9; }

builtin_interfaces::msg::Time time_msg_from_seconds(double s) {
  // The int32 range, checked in double before the product can overflow the int64 below.
  constexpr double lo = static_cast<double>(std::numeric_limits<std::int32_t>::min());
  constexpr double hi = static_cast<double>(std::numeric_limits<std::int32_t>::max()) + 1.0;
  if (!std::isfinite(s) || s < lo || s >= hi)
    throw std::out_of_range("builtin_interfaces/Time: " + describe(s) +
                            " is not a time an int32 of seconds holds");
  return time_msg_from_nanoseconds(std::llround(s * 1e9));
}

builtin_interfaces::msg::Time time_msg_from_nanoseconds(std::int64_t ns) {
  // Floor division: the nanoseconds stay in [0, 10⁹) for times before the epoch too.
  std::int64_t sec = ns / kNsPerS, nanosec = ns % kNsPerS;
  if (nanosec < 0) {
    sec -= 1;
    nanosec += kNsPerS;
  }
  if (sec < std::numeric_limits<std::int32_t>::min() ||
      sec > std::numeric_limits<std::int32_t>::max())
    throw std::out_of_range("builtin_interfaces/Time: " + std::to_string(ns) +
                            " ns is not a time an int32 of seconds holds");
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(nanosec));
  return t;
}

}  // namespace mavi
