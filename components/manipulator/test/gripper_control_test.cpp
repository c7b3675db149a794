#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavi/manipulator/gripper_control.hpp"

namespace mavi::manipulator {
namespace {

const ArmStatics kStatics;
const GripperSpec kSpec{"gripper", 0.0, 1.2, 0.085};

// The fingers move towards the goal at the closing speed until they meet an object of `object`
// m (0: none), where they stop and the motor draws its Goal Current.
struct Fingers {
  double q = 0.0, v = 0.0, current = 0.0;
  void step(const GripperController& c, double object, double dt) {
    const double blocked_at = object > 0 ? kSpec.position(object) : 1e9;
    const double error = c.goal_position() - q;
    v = std::clamp(error * 8.0, -2.0, 2.0);
    double next = q + v * dt;
    current = 0.05 * v;
    if (v > 0 && next >= blocked_at) {
      next = blocked_at;
      v = 0;
      current = c.goal_current();
    }
    q = next;
  }
};

TEST(GripperControl, ClosingOnAnObjectIsAGraspWithItsWidth) {
  GripperController c(kSpec, kStatics);
  ASSERT_FALSE(c.command(GripperAction::kClose, 0, 15.0));
  // 15 N through 0.0708 m/rad at 1.5 N·m/A.
  EXPECT_NEAR(c.goal_current(), 15.0 * 0.085 / 1.2 / 1.5, 1e-9);
  Fingers f;
  for (int i = 0; i < 200 && c.state() == GripperController::State::kMoving; ++i) {
    f.step(c, 0.04, 0.01);
    c.update(f.q, f.v, f.current, 0.01);
  }
  EXPECT_EQ(c.state(), GripperController::State::kGrasped);
  ASSERT_TRUE(c.object_width());
  EXPECT_NEAR(*c.object_width(), 0.04, 1e-6);
  EXPECT_NEAR(c.force(), c.goal_current() * 1.5 / (0.085 / 1.2), 1e-9);
}

TEST(GripperControl, ClosingOnNothingReachesClosedAndOpeningReachesOpen) {
  GripperController c(kSpec, kStatics);
  ASSERT_FALSE(c.command(GripperAction::kClose, 0, 0));
  Fingers f;
  for (int i = 0; i < 300 && c.state() == GripperController::State::kMoving; ++i) {
    f.step(c, 0.0, 0.01);
    c.update(f.q, f.v, f.current, 0.01);
  }
  EXPECT_EQ(c.state(), GripperController::State::kReached);
  EXPECT_FALSE(c.object_width());
  ASSERT_FALSE(c.command(GripperAction::kMove, 0.05, 0));
  for (int i = 0; i < 300 && c.state() == GripperController::State::kMoving; ++i) {
    f.step(c, 0.0, 0.01);
    c.update(f.q, f.v, f.current, 0.01);
  }
  EXPECT_EQ(c.state(), GripperController::State::kReached);
  EXPECT_NEAR(c.width(), 0.05, 0.003);
}

TEST(GripperControl, BadCommandsAreRefusedAndChangeNothing) {
  GripperController c(kSpec, kStatics);
  EXPECT_TRUE(c.command(GripperAction::kMove, 0.2, 0));
  EXPECT_TRUE(c.command(GripperAction::kMove, std::numeric_limits<double>::quiet_NaN(), 0));
  EXPECT_TRUE(c.command(GripperAction::kClose, 0, 500));
  EXPECT_TRUE(c.command(GripperAction::kClose, 0, -1));
  EXPECT_FALSE(c.has_goal());
  EXPECT_EQ(c.state(), GripperController::State::kIdle);
}

}  // namespace
}  // namespace mavi::manipulator
