#include "mavi/station/haptic_cues.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mavi::station {
namespace {

TEST(HapticCues, ContactOnTheWayUpThenEveryHalfSecondWithHysteresis) {
  HapticCues h(HapticParams{.contact_force_n = 5, .hysteresis = 0.2, .repeat_s = 0.5});
  EXPECT_FALSE(h.wrench(0.0, 4.9));
  const auto first = h.wrench(0.1, 6);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->cue, "contact");
  EXPECT_NEAR(first->strength, 0.6, 1e-9);
  EXPECT_FALSE(h.wrench(0.2, 7));
  EXPECT_FALSE(h.wrench(0.3, 4.5)) << "hovering in the hysteresis: quiet";
  EXPECT_FALSE(h.wrench(0.35, 5.5)) << "still the same contact, within repeat_s";
  ASSERT_TRUE(h.wrench(0.6, 6)) << "the repeat";
  EXPECT_FALSE(h.wrench(0.7, 3.9)) << "below 4 N: the contact is over";
  const auto again = h.wrench(0.75, 20);
  ASSERT_TRUE(again) << "a new contact cues at once";
  EXPECT_EQ(again->strength, 1.0);
  EXPECT_FALSE(h.wrench(0.8, NAN));
}

TEST(HapticCues, GraspOnEachGrippersRisingEdge) {
  HapticCues h;
  EXPECT_FALSE(h.gripper("gripper", false));
  const auto g = h.gripper("gripper", true);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->cue, "grasp");
  EXPECT_FALSE(h.gripper("gripper", true));
  EXPECT_TRUE(h.gripper("base_gripper", true)) << "each gripper on its own";
  EXPECT_FALSE(h.gripper("gripper", false));
  EXPECT_TRUE(h.gripper("gripper", true));
}

TEST(HapticCues, SlowEveryHalfSecondWhileSlowed) {
  HapticCues h(HapticParams{.repeat_s = 0.5});
  EXPECT_FALSE(h.tick(0));
  h.collision_state("slow: lidar 0.12 m from the footprint");
  ASSERT_TRUE(h.tick(1.0));
  EXPECT_EQ(h.tick(1.0).has_value(), false);
  EXPECT_FALSE(h.tick(1.4));
  EXPECT_TRUE(h.tick(1.5));
  h.collision_state("stop: lidar 0.03 m from the footprint");
  EXPECT_FALSE(h.tick(3.0)) << "stopped is not slowed";
  h.collision_state("slow, approaching: ultrasonic_2");
  EXPECT_TRUE(h.tick(3.1)) << "slowed again: at once";
  h.collision_state("free");
  EXPECT_FALSE(h.tick(5));
}

}  // namespace
}  // namespace mavi::station
