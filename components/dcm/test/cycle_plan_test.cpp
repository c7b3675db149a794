#include <gtest/gtest.h>

#include <map>

#include "mavi/dcm/cycle_plan.hpp"

namespace mavi::dcm {
namespace {

BusLayout robot() {
  return load_bus_layout(std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml");
}

std::vector<std::uint8_t> every_id(const BusLayout& layout) {
  std::vector<std::uint8_t> ids;
  for (const auto& d : layout.devices) ids.push_back(d.id);
  return ids;
}

TEST(CyclePlan, GroupsServosByGoalRegisterAndReadsEveryServoInOnePacket) {
  const BusLayout layout = robot();
  const CyclePlan plan = make_cycle_plan(layout, every_id(layout));
  EXPECT_EQ(plan.velocity_servos, (std::vector<std::uint8_t>{1, 2, 3, 4}));
  EXPECT_EQ(plan.position_servos.size(), 11u);  // lift, arm, grippers, head
  EXPECT_EQ(plan.state_servos.size(), 15u);
  EXPECT_EQ(plan.every_cycle_modules, (std::vector<std::uint8_t>{20, 21, 50}));
  EXPECT_EQ(plan.rotating_modules.size(), 12u);
}

TEST(CyclePlan, EveryUltrasonicIsReadOnceEveryFourCyclesAndEveryServosHealthInTurn) {
  const BusLayout layout = robot();
  const CyclePlan plan = make_cycle_plan(layout, every_id(layout));
  std::map<std::uint8_t, int> reads;
  std::map<std::uint8_t, int> health;
  for (std::uint64_t cycle = 0; cycle < 60; ++cycle) {
    for (const auto& e : plan.bulk_entries(cycle, layout)) {
      (e.address == cycle_span::kServoHealthAddress ? health : reads)[e.id]++;
    }
  }
  for (std::uint8_t id = 30; id <= 41; ++id) EXPECT_EQ(reads[id], 15) << int(id);  // 60 cycles / 4
  for (std::uint8_t id : {20, 21, 50}) EXPECT_EQ(reads[id], 60) << int(id);
  for (std::uint8_t id = 1; id <= 15; ++id)
    EXPECT_EQ(health[id], 4) << int(id);  // 60 cycles / 15 servos
}

// The target: the whole layout at 100 Hz within 0.7 of a 1 Mbps line. Counted by hand:
// Sync Write velocity 14 + 4·5 = 34 B, Sync Write position 14 + 11·5 = 69 B, Sync Read 14 + 15 = 29
// B and 15 replies of 21 B = 315 B, Bulk Read of 7 entries 10 + 35 = 45 B and replies 2·35 + 29 +
// 3·15 + 14 = 158 B: 650 B = 6.5 ms of the 10 ms period.
TEST(CyclePlan, TheFullLayoutFitsWithinSeventyPercentOfTheLine) {
  const BusLayout layout = robot();
  const CyclePlan plan = make_cycle_plan(layout, every_id(layout));
  const BusBudget b = cycle_budget(plan, layout, 1'000'000, 0, std::chrono::milliseconds(10));
  EXPECT_EQ(b.bytes_to_devices, 34u + 69u + 29u + 45u);
  EXPECT_EQ(b.bytes_from_devices, 315u + 158u);
  EXPECT_EQ(b.line_time, std::chrono::microseconds(6500));
  EXPECT_NEAR(b.utilization, 0.65, 1e-9);
  EXPECT_LE(b.utilization, 0.7);
}

TEST(CyclePlan, TheFactoryReturnDelayAloneWouldBreakThePeriod) {
  const BusLayout layout = robot();
  const CyclePlan plan = make_cycle_plan(layout, every_id(layout));
  // 250 × 2 µs = 500 µs before each of 22 replies: 11 ms more than the line time.
  const BusBudget b = cycle_budget(plan, layout, 1'000'000, 250, std::chrono::milliseconds(10));
  EXPECT_EQ(b.return_delays, std::chrono::microseconds(22 * 500));
  EXPECT_GT(b.utilization, 1.0);
}

TEST(CyclePlan, MissingDevicesAreLeftOut) {
  const BusLayout layout = robot();
  std::vector<std::uint8_t> present;
  for (std::uint8_t id : every_id(layout)) {
    if (id != 2 && id != 20 && id != 33) present.push_back(id);
  }
  const CyclePlan plan = make_cycle_plan(layout, present);
  EXPECT_EQ(plan.velocity_servos, (std::vector<std::uint8_t>{1, 3, 4}));
  EXPECT_EQ(plan.every_cycle_modules, (std::vector<std::uint8_t>{21, 50}));
  for (std::uint64_t cycle = 0; cycle < 12; ++cycle) {
    for (const auto& e : plan.bulk_entries(cycle, layout)) EXPECT_NE(e.id, 33);
  }
}

TEST(CyclePlan, ModuleOutputBlocksCoverEveryOutputAndTheCounter) {
  EXPECT_EQ(cycle_span::module_output_length(imu_module()), 24);
  EXPECT_EQ(cycle_span::module_output_length(ultrasonic_module()), 4);
  EXPECT_EQ(cycle_span::module_output_length(force_module()), 18);
}

}  // namespace
}  // namespace mavi::dcm
