#include "mavi/geometry/time_conversions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mavi {
namespace {

builtin_interfaces::msg::Time msg(std::int32_t sec, std::uint32_t nanosec) {
  builtin_interfaces::msg::Time t;
  t.sec(sec);
  t.nanosec(nanosec);
  return t;
}

// A clock of its own, as the runtime's mavi::Time is (a time_point of a tag type).
struct TestClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<TestClock, duration>;
  static constexpr bool is_steady = false;
};

TEST(TimeConversions, SecondsAddsTheNanoseconds) {
  EXPECT_DOUBLE_EQ(seconds(msg(0, 0)), 0.0);
  EXPECT_DOUBLE_EQ(seconds(msg(12, 500'000'000)), 12.5);
  EXPECT_DOUBLE_EQ(seconds(msg(-1, 750'000'000)), -0.25);  // before the epoch
  EXPECT_NEAR(seconds(msg(1'700'000'000, 123'456'789)), 1'700'000'000.123456789, 1e-6);
}

TEST(TimeConversions, FromSecondsKeepsTheNanosecondsPositive) {
  const auto t = time_msg_from_seconds(-0.25);
  EXPECT_EQ(t.sec(), -1);
  EXPECT_EQ(t.nanosec(), 750'000'000u);
  const auto whole = time_msg_from_seconds(-2.0);
  EXPECT_EQ(whole.sec(), -2);
  EXPECT_EQ(whole.nanosec(), 0u);
  const auto tiny = time_msg_from_seconds(-1e-9);
  EXPECT_EQ(tiny.sec(), -1);
  EXPECT_EQ(tiny.nanosec(), 999'999'999u);
  const auto pos = time_msg_from_seconds(3.000000001);
  EXPECT_EQ(pos.sec(), 3);
  EXPECT_EQ(pos.nanosec(), 1u);
}

TEST(TimeConversions, FromSecondsRoundsToTheNearestNanosecondAcrossTheSecond) {
  const auto t = time_msg_from_seconds(4.9999999999);  // 0.1 ns short of 5 s
  EXPECT_EQ(t.sec(), 5);
  EXPECT_EQ(t.nanosec(), 0u);
}

TEST(TimeConversions, SecondsRoundTrip) {
  for (double s : {0.0, 0.001, 1.5, -1.5, 59.999999999, -1e-3, 1'700'000'000.25, -2'000'000'000.5})
    EXPECT_NEAR(seconds(time_msg_from_seconds(s)), s, 1e-9 * std::max(1.0, std::abs(s)) + 1e-9)
        << s;
}

TEST(TimeConversions, RefusesWhatAnInt32OfSecondsCannotHold) {
  EXPECT_THROW(time_msg_from_seconds(std::nan("")), std::out_of_range);
  EXPECT_THROW(time_msg_from_seconds(std::numeric_limits<double>::infinity()), std::out_of_range);
  EXPECT_THROW(time_msg_from_seconds(3e9), std::out_of_range);
  EXPECT_THROW(time_msg_from_seconds(-3e9), std::out_of_range);
  EXPECT_THROW(time_msg_from_nanoseconds(std::numeric_limits<std::int64_t>::max()),
               std::out_of_range);
  try {
    time_msg_from_seconds(3e9);
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("3000000000"), std::string::npos) << e.what();
  }
  // The ends of the range itself are fine.
  EXPECT_EQ(time_msg_from_seconds(-2147483648.0).sec(), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(time_msg_from_nanoseconds(2147483647'999999999).sec(),
            std::numeric_limits<std::int32_t>::max());
}

TEST(TimeConversions, ChronoTimePointsRoundTripToTheNanosecond) {
  for (std::int64_t ns :
       {0LL, 1LL, -1LL, 1'500'000'000LL, -1'500'000'000LL, 1'700'000'000'123'456'789LL}) {
    const TestClock::time_point t{std::chrono::nanoseconds(ns)};
    const builtin_interfaces::msg::Time m = to_time_msg(t);
    EXPECT_LT(m.nanosec(), 1'000'000'000u);
    EXPECT_EQ(time_point_from_msg<TestClock::time_point>(m), t) << ns;
  }
  const auto m = to_time_msg(TestClock::time_point{std::chrono::milliseconds(-250)});
  EXPECT_EQ(m.sec(), -1);
  EXPECT_EQ(m.nanosec(), 750'000'000u);
}

TEST(TimeConversions, ChronoWorksWithOtherClocksAndCoarserDurations) {
  using Ms = std::chrono::time_point<std::chrono::system_clock, std::chrono::milliseconds>;
  const Ms t{std::chrono::milliseconds(12'345)};
  const auto m = to_time_msg(t);
  EXPECT_EQ(m.sec(), 12);
  EXPECT_EQ(m.nanosec(), 345'000'000u);
  EXPECT_EQ(time_point_from_msg<Ms>(m), t);
  EXPECT_EQ(time_point_from_msg<Ms>(msg(1, 999'999'999)), Ms{std::chrono::milliseconds(1'999)});
}

}  // namespace
}  // namespace mavi
