#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavi/locomotion/command_mux.hpp"
#include "mavi/locomotion/velocity_limiter.hpp"

namespace mavi::locomotion {
namespace {

TEST(CommandMux, TheFreshCommandOfTheHighestPriorityWins) {
  CommandMux mux({{"navigation", 10, 0.5}, {"teleop", 50, 0.2}, {"safety", 100, 0.1}});
  EXPECT_FALSE(mux.active(0.0));
  mux.submit("navigation", {0.3, 0, 0}, 0.0);
  mux.submit("teleop", {0.1, 0, 0}, 0.05);
  EXPECT_EQ(mux.active(0.1)->source, "teleop");
  EXPECT_EQ(mux.active(0.3)->source, "navigation");  // teleop older than its 0.2 s
  EXPECT_FALSE(mux.active(0.6));
  mux.submit("safety", {0, 0, 0}, 0.6);
  EXPECT_EQ(mux.active(0.65)->source, "safety");
}

TEST(CommandMux, NonFiniteCommandsAndUnknownSourcesAreRejected) {
  CommandMux mux({{"teleop", 50, 0.2}});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mux.submit("teleop", {nan, 0, 0}, 0.0), CommandMux::Result::kNotFinite);
  EXPECT_EQ(mux.submit("teleop", {0, std::numeric_limits<double>::infinity(), 0}, 0.0),
            CommandMux::Result::kNotFinite);
  EXPECT_EQ(mux.submit("joystick", {0.1, 0, 0}, 0.0), CommandMux::Result::kUnknownSource);
  EXPECT_FALSE(mux.active(0.01));
  EXPECT_EQ(mux.rejected(), 3u);
  EXPECT_THROW(CommandMux({{"a", 1, 0.2}, {"a", 2, 0.2}}), std::invalid_argument);
}

TEST(VelocityLimiter, RampsUpAndDownWithinItsLimits) {
  VelocityLimiter l(
      {AxisLimits{0.5, 0.5, 1.0}, AxisLimits{0.5, 0.5, 1.0}, AxisLimits{1.0, 1.0, 2.0}});
  for (int i = 0; i < 10; ++i) l.step({10.0, 0, 0}, 0.1);  // a huge command: clamped, then ramped
  EXPECT_NEAR(l.current().vx, 0.5, 1e-12);
  l.step({0, 0, 0}, 0.1);
  EXPECT_NEAR(l.current().vx, 0.4, 1e-12);                // decelerates at 1.0
  for (int i = 0; i < 4; ++i) l.step({-0.5, 0, 0}, 0.1);  // 0.4 down to 0 at 1.0/s
  EXPECT_NEAR(l.current().vx, 0.0, 1e-12)
      << "through zero only at the deceleration rate, stopping there";
  l.step({-0.5, 0, 0}, 0.1);
  EXPECT_NEAR(l.current().vx, -0.05, 1e-12);  // then accelerating the other way
  EXPECT_DOUBLE_EQ(l.longest_stop_s(), 0.5);
  // Beyond a speed limit the command is scaled as a whole: (2, 1, 0) becomes (0.5, 0.25, 0).
  const Twist2D scaled = l.within_speed_limits({2.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(scaled.vx, 0.5);
  EXPECT_DOUBLE_EQ(scaled.vy, 0.25);
}

}  // namespace
}  // namespace mavi::locomotion
