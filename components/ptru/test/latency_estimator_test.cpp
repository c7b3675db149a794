#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mavi/ptru/latency_estimator.hpp"

namespace mavi::ptru {
namespace {

TEST(LatencyEstimator, FindsTheDelayOfALaggingServo) {
  LatencyEstimator e;
  // Commands: a head turning to and fro; the joint follows 60 ms late through a 30 ms lag.
  double joint = 0;
  for (int i = 0; i < 400; ++i) {
    const double t = i * 0.01;
    e.command(t, {0.5 * std::sin(2 * M_PI * 0.5 * t), 0.2 * std::sin(2 * M_PI * 0.3 * t), 0});
    const double delayed = 0.5 * std::sin(2 * M_PI * 0.5 * (t - 0.06));
    joint += (delayed - joint) * (1 - std::exp(-0.01 / 0.03));
    e.measured(t, {joint, 0.2 * std::sin(2 * M_PI * 0.3 * (t - 0.09)), 0});
  }
  const auto d = e.update();
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 0.09, 0.02);
}

TEST(LatencyEstimator, AJumpOfTheCommandIsNotTakenForADelay) {
  LatencyEstimator e;
  double joint = 0;
  for (int i = 0; i < 300; ++i) {
    const double t = i * 0.01, goal = t < 1.0 ? 0.0 : 1.4;  // a jump: the servo slews at 5 rad/s
    e.command(t, {goal, 0, 0});
    joint += std::clamp(goal - joint, -0.05, 0.05);
    e.measured(t, {joint, 0, 0});
  }
  EXPECT_FALSE(e.update());
}

TEST(LatencyEstimator, AStillHeadSaysNothing) {
  LatencyEstimator e;
  for (int i = 0; i < 300; ++i) {
    e.command(i * 0.01, {0.1, 0, 0});
    e.measured(i * 0.01, {0.1, 0, 0});
  }
  EXPECT_FALSE(e.update());
}

}  // namespace
}  // namespace mavi::ptru
