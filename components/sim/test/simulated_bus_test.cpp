// Every instruction and every error number a device can answer with, against the simulated bus.
#include <gtest/gtest.h>

#include "mavi/sim/simulated_bus.hpp"

namespace mavi::sim {
namespace {

using dcm::ErrorNumber;
using dcm::Packet;
using Bytes = std::vector<std::uint8_t>;
namespace addr = dcm::mx106_address;

Bytes le(std::int64_t v, std::size_t n) {
  Bytes b;
  dcm::put_le(b, static_cast<std::uint32_t>(v), n);
  return b;
}

class SimBus : public ::testing::Test {
 protected:
  void SetUp() override {
    for (std::uint8_t id : {1, 2, 3}) bus.add(SimulatedDevice(dcm::mx106(), id));
  }
  // The one status reply to `p`, parsed.
  dcm::Status one(const Packet& p) {
    const auto replies = bus.handle(p);
    EXPECT_EQ(replies.size(), 1u);
    if (replies.size() != 1) return {};
    return *dcm::parse_status(replies.front());
  }
  ErrorNumber write_error(std::uint8_t id, std::uint16_t address, const Bytes& data) {
    return one(dcm::write(id, address, data)).error;
  }
  SimulatedBus bus;
};

TEST_F(SimBus, PingAnswersModelNumberAndFirmware) {
  const auto s = one(dcm::ping(2));
  EXPECT_EQ(s.id, 2);
  EXPECT_EQ(s.error, ErrorNumber::kNone);
  ASSERT_EQ(s.data.size(), 3u);
  EXPECT_EQ(dcm::get_le(s.data, 0, 2), 321u);
  EXPECT_TRUE(bus.handle(dcm::ping(9)).empty()) << "an absent ID answers nothing";
}

TEST_F(SimBus, BroadcastPingIsAnsweredByEveryDeviceInIdOrder) {
  const auto replies = bus.handle(dcm::ping(dcm::kBroadcastId));
  ASSERT_EQ(replies.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(replies[i].id, i + 1);
}

TEST_F(SimBus, ReadAndWriteOfGoalPosition) {
  EXPECT_EQ(write_error(1, addr::kGoalPosition, le(1000, 4)), ErrorNumber::kNone);
  const auto s = one(dcm::read(1, addr::kGoalPosition, 4));
  EXPECT_EQ(dcm::get_le(s.data, 0, 4), 1000u);
  EXPECT_EQ(bus.device(1)->value("goal_position"), 1000);
}

TEST_F(SimBus, ErrorNumbersOfWrites) {
  EXPECT_EQ(write_error(1, addr::kPresentPosition, le(5, 4)), ErrorNumber::kAccess) << "read only";
  EXPECT_EQ(write_error(1, addr::kTorqueEnable, le(2, 1)), ErrorNumber::kDataRange)
      << "torque enable is 0 or 1";
  EXPECT_EQ(write_error(1, addr::kGoalPosition, le(5, 2)), ErrorNumber::kDataLength)
      << "2 of 4 bytes";
  EXPECT_EQ(write_error(1, addr::kGoalPosition + 1, le(5, 2)), ErrorNumber::kDataLength)
      << "inside an item";
  EXPECT_EQ(write_error(1, 14, le(0, 1)), ErrorNumber::kAccess) << "reserved address";
  EXPECT_EQ(write_error(1, addr::kGoalVelocity, le(300, 4)), ErrorNumber::kDataLimit)
      << "beyond velocity limit 210";
  EXPECT_EQ(write_error(1, addr::kGoalVelocity, le(-200, 4)), ErrorNumber::kNone);
}

TEST_F(SimBus, EepromIsWritableOnlyWithTorqueOff) {
  EXPECT_EQ(write_error(1, addr::kOperatingMode, le(1, 1)), ErrorNumber::kNone);
  EXPECT_EQ(write_error(1, addr::kTorqueEnable, le(1, 1)), ErrorNumber::kNone);
  EXPECT_EQ(write_error(1, addr::kOperatingMode, le(3, 1)), ErrorNumber::kAccess);
  EXPECT_EQ(bus.device(1)->value("operating_mode"), 1);
}

TEST_F(SimBus, PositionLimitsBindOnlyInPositionMode) {
  EXPECT_EQ(write_error(1, 48, le(3000, 4)), ErrorNumber::kNone);  // max position limit
  EXPECT_EQ(write_error(1, addr::kGoalPosition, le(3500, 4)), ErrorNumber::kDataLimit);
  EXPECT_EQ(write_error(1, addr::kOperatingMode, le(4, 1)),
            ErrorNumber::kNone);  // extended position
  EXPECT_EQ(write_error(1, addr::kGoalPosition, le(3500, 4)), ErrorNumber::kNone);
}

TEST_F(SimBus, RegWriteWaitsForAction) {
  EXPECT_EQ(one(dcm::action(1)).error, ErrorNumber::kInstruction) << "nothing registered";
  EXPECT_EQ(one(dcm::reg_write(1, addr::kGoalPosition, le(777, 4))).error, ErrorNumber::kNone);
  EXPECT_EQ(bus.device(1)->value("goal_position"), 2048);
  EXPECT_EQ(bus.device(1)->value("registered_instruction"), 1);
  EXPECT_EQ(one(dcm::action(1)).error, ErrorNumber::kNone);
  EXPECT_EQ(bus.device(1)->value("goal_position"), 777);
  EXPECT_EQ(bus.device(1)->value("registered_instruction"), 0);
}

TEST_F(SimBus, UnknownInstructionAndResultFail) {
  EXPECT_EQ(one(Packet{1, 0x7F, {}}).error, ErrorNumber::kInstruction);
  bus.device(1)->set_value("present_velocity", 10);
  EXPECT_EQ(one(dcm::clear_multi_turn(1)).error, ErrorNumber::kResultFail) << "clear while moving";
  bus.device(1)->set_value("present_velocity", 0);
  bus.device(1)->set_value("present_position", 4096 * 3 + 100);
  EXPECT_EQ(one(dcm::clear_multi_turn(1)).error, ErrorNumber::kNone);
  EXPECT_EQ(bus.device(1)->value("present_position"), 100);
}

TEST_F(SimBus, StatusReturnLevelSilencesReplies) {
  EXPECT_EQ(write_error(2, addr::kStatusReturnLevel, le(1, 1)), ErrorNumber::kNone);
  EXPECT_TRUE(bus.handle(dcm::write(2, addr::kGoalPosition, le(10, 4))).empty());
  EXPECT_EQ(bus.device(2)->value("goal_position"), 10) << "applied, just not answered";
  EXPECT_EQ(bus.handle(dcm::read(2, addr::kGoalPosition, 4)).size(), 1u);
  bus.handle(dcm::write(2, addr::kStatusReturnLevel, le(0, 1)));
  EXPECT_TRUE(bus.handle(dcm::read(2, addr::kGoalPosition, 4)).empty());
  EXPECT_EQ(bus.handle(dcm::ping(2)).size(), 1u) << "ping is always answered";
}

TEST_F(SimBus, BroadcastWritesApplyToAllAndAreNotAnswered) {
  EXPECT_TRUE(bus.handle(dcm::write(dcm::kBroadcastId, addr::kGoalPosition, le(99, 4))).empty());
  for (std::uint8_t id : {1, 2, 3}) EXPECT_EQ(bus.device(id)->value("goal_position"), 99);
  EXPECT_TRUE(bus.handle(dcm::read(dcm::kBroadcastId, addr::kGoalPosition, 4)).empty());
}

TEST_F(SimBus, SyncReadAnswersInTheOrderOfItsIdList) {
  bus.device(3)->set_value("present_position", 3333);
  bus.device(1)->set_value("present_position", 1111);
  const std::uint8_t ids[] = {3, 7, 1};
  const auto replies = bus.handle(dcm::sync_read(addr::kPresentPosition, 4, ids));
  ASSERT_EQ(replies.size(), 2u) << "ID 7 is absent";
  EXPECT_EQ(replies[0].id, 3);
  EXPECT_EQ(dcm::get_le(dcm::parse_status(replies[0])->data, 0, 4), 3333u);
  EXPECT_EQ(replies[1].id, 1);
  EXPECT_EQ(dcm::get_le(dcm::parse_status(replies[1])->data, 0, 4), 1111u);
}

TEST_F(SimBus, SyncWriteAndBulkWriteApplyPerDevice) {
  const dcm::SyncWriteEntry entries[] = {{1, le(100, 4)}, {3, le(300, 4)}};
  EXPECT_TRUE(bus.handle(dcm::sync_write(addr::kGoalPosition, 4, entries)).empty());
  EXPECT_EQ(bus.device(1)->value("goal_position"), 100);
  EXPECT_EQ(bus.device(2)->value("goal_position"), 2048);
  EXPECT_EQ(bus.device(3)->value("goal_position"), 300);
  const dcm::BulkWriteEntry bulk[] = {{2, addr::kGoalVelocity, le(50, 4)},
                                      {3, addr::kTorqueEnable, le(1, 1)}};
  EXPECT_TRUE(bus.handle(dcm::bulk_write(bulk)).empty());
  EXPECT_EQ(bus.device(2)->value("goal_velocity"), 50);
  EXPECT_EQ(bus.device(3)->value("torque_enable"), 1);
}

TEST_F(SimBus, BulkReadReadsDifferentItemsPerDevice) {
  const dcm::BulkReadEntry reads[] = {{2, addr::kPresentInputVoltage, 2},
                                      {1, addr::kPresentTemperature, 1}};
  const auto replies = bus.handle(dcm::bulk_read(reads));
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0].id, 2);
  EXPECT_EQ(dcm::parse_status(replies[0])->data.size(), 2u);
  EXPECT_EQ(replies[1].id, 1);
  EXPECT_EQ(dcm::parse_status(replies[1])->data.size(), 1u);
}

TEST_F(SimBus, FactoryResetAndReboot) {
  EXPECT_EQ(write_error(2, addr::kId, le(9, 1)), ErrorNumber::kNone);
  EXPECT_EQ(bus.device(2), nullptr) << "ID 2 is free now";
  ASSERT_NE(bus.device(9), nullptr);
  EXPECT_EQ(one(dcm::ping(9)).id, 9);
  EXPECT_TRUE(bus.handle(dcm::ping(2)).empty());
  SimulatedDevice& d = *bus.device(9);
  // Factory reset answered from the ID it had, then everything but the ID restored (option 1).
  d.set_value("return_delay_time", 0);
  auto r = d.handle(dcm::factory_reset(9, 0x01));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->id, 9);
  EXPECT_EQ(d.value("return_delay_time"), 250);
  EXPECT_EQ(d.id(), 9);
  r = d.handle(dcm::factory_reset(9, 0xFF));
  EXPECT_EQ(r->id, 9);
  EXPECT_EQ(d.id(), 1) << "option 0xFF resets the ID too";
  EXPECT_EQ(dcm::parse_status(*d.handle(dcm::factory_reset(1, 0x05)))->error,
            ErrorNumber::kDataRange);
  // Reboot: RAM to initial values, EEPROM kept.
  d.handle(dcm::write(1, addr::kReturnDelayTime, le(5, 1)));
  d.handle(dcm::write(1, addr::kTorqueEnable, le(1, 1)));
  EXPECT_EQ(dcm::parse_status(*d.handle(dcm::factory_reset(1, 0x01)))->error, ErrorNumber::kAccess)
      << "no factory reset with torque on";
  d.handle(dcm::reboot(1));
  EXPECT_EQ(d.value("torque_enable"), 0);
  EXPECT_EQ(d.value("return_delay_time"), 5);
}

TEST_F(SimBus, AHardwareErrorSetsTheAlertBitAndCutsTorque) {
  bus.handle(dcm::write(1, addr::kTorqueEnable, le(1, 1)));
  bus.device(1)->raise_hardware_error(0x20);  // overload, one of the default shutdown conditions
  const auto s = one(dcm::ping(1));
  EXPECT_TRUE(s.hardware_alert);
  EXPECT_EQ(s.error, ErrorNumber::kNone);
  EXPECT_EQ(bus.device(1)->value("torque_enable"), 0);
  EXPECT_EQ(bus.device(1)->value("hardware_error_status"), 0x20);
}

TEST_F(SimBus, TheBusWatchdogStopsAServoNobodySpeaksTo) {
  using std::chrono::milliseconds;
  bus.handle(dcm::write(1, addr::kOperatingMode, le(1, 1)));  // velocity mode
  bus.handle(dcm::write(1, addr::kTorqueEnable, le(1, 1)));
  bus.handle(dcm::write(1, addr::kBusWatchdog, le(5, 1)));  // 100 ms
  bus.handle(dcm::write(1, addr::kGoalVelocity, le(100, 4)));
  for (int i = 0; i < 9; ++i) {
    bus.step(milliseconds(10));
    const std::uint8_t ids[] = {1, 2};
    bus.handle(
        dcm::sync_read(addr::kPresentPosition, 4, ids));  // being read counts as being spoken to
  }
  bus.step(milliseconds(90));
  EXPECT_EQ(bus.device(1)->value("goal_velocity"), 100);
  bus.step(milliseconds(20));  // 110 ms of silence
  EXPECT_EQ(bus.device(1)->value("goal_velocity"), 0);
  EXPECT_EQ(bus.device(1)->value("bus_watchdog"), -1);
  EXPECT_EQ(write_error(1, addr::kGoalVelocity, le(100, 4)),
            ErrorNumber::kDataRange);  // refused until cleared
  EXPECT_EQ(write_error(1, addr::kBusWatchdog, le(0, 1)), ErrorNumber::kNone);
  EXPECT_EQ(write_error(1, addr::kGoalVelocity, le(100, 4)), ErrorNumber::kNone);
  // Servo 2 never had a watchdog armed, servo 3 no torque: neither stopped.
  EXPECT_EQ(bus.device(2)->value("bus_watchdog"), 0);
  EXPECT_EQ(write_error(1, addr::kBusWatchdog, le(-1, 1)),
            ErrorNumber::kDataRange);  // -1 is the device's to set
}

TEST_F(SimBus, MalformedInstructionsAreAnsweredWithErrorsNotCrashes) {
  EXPECT_EQ(one(Packet{1, 0x02, {0x84}}).error, ErrorNumber::kDataLength) << "read without length";
  EXPECT_EQ(one(Packet{1, 0x03, {0x74}}).error, ErrorNumber::kDataLength) << "write without data";
  EXPECT_EQ(one(dcm::read(1, 140, 20)).error, ErrorNumber::kDataRange) << "read past the table";
  EXPECT_TRUE(bus.handle(Packet{dcm::kBroadcastId, 0x82, {0x84}}).empty()) << "short sync read";
  EXPECT_TRUE(bus.handle(Packet{dcm::kBroadcastId, 0x92, {1, 2, 3}}).empty()) << "short bulk read";
  EXPECT_TRUE(bus.handle(Packet{dcm::kBroadcastId, 0x93, {1, 0x74, 0, 9, 0, 1}}).empty())
      << "truncated bulk write";
  EXPECT_EQ(bus.device(1)->value("goal_position"), 2048);
}

}  // namespace
}  // namespace mavi::sim

namespace mavi::sim {
namespace {

TEST(SensorModules, AnswerPingAndBulkReadLikeAnyDevice) {
  SimulatedBus bus;
  bus.add(SimulatedDevice(dcm::imu_module(), 20));
  bus.add(SimulatedDevice(dcm::ultrasonic_module(), 30));
  bus.device(30)->set_value("distance_mm", 1234);
  const auto ping = dcm::parse_status(bus.handle(dcm::ping(20)).at(0));
  EXPECT_EQ(dcm::get_le(ping->data, 0, 2), 0x4D01u);
  const dcm::BulkReadEntry reads[] = {{20, 128, 24}, {30, 128, 4}};
  const auto replies = bus.handle(dcm::bulk_read(reads));
  ASSERT_EQ(replies.size(), 2u);
  const auto imu = dcm::parse_status(replies[0])->data;
  EXPECT_EQ(dcm::get_le(imu, 0, 2), 16384u) << "identity quaternion, w = 2^14";
  EXPECT_EQ(dcm::get_le(dcm::parse_status(replies[1])->data, 0, 2), 1234u);
  std::vector<std::uint8_t> value;
  dcm::put_le(value, 5, 2);
  EXPECT_EQ(bus.device(30)->write(128, value), dcm::ErrorNumber::kAccess)
      << "outputs are read only";
}

}  // namespace
}  // namespace mavi::sim
