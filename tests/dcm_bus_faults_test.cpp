// The DCM's bus cycle against the simulated bus over a real pty, when things go wrong: missing
// devices and their recovery, resets, a lost link, hardware faults, wrong models, and corrupted
// replies never passed on as data. The fixture: bus_cycle_on_sim_bus.hpp.
#include "bus_cycle_on_sim_bus.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;
using dcm::DeviceStatus;

TEST_F(BusCycleOnSimBus, AMissingDeviceLeavesTheCycleAndRejoinsWhenItAnswers) {
  start_cycle();
  run(2);
  pause();
  sim::SimulatedDevice elbow = *bus.device(7);
  bus.remove(7);
  resume();
  run(12);  // 10 reads without a reply
  EXPECT_EQ(status(7).state, DeviceStatus::State::kMissing);
  EXPECT_FALSE(status(7).fresh);
  EXPECT_TRUE(any_event("id 7 (elbow): missing"));
  EXPECT_EQ(std::count(cycle->plan().state_servos.begin(), cycle->plan().state_servos.end(), 7), 0);
  const auto timeouts = master->stats().timeouts;
  run(5);
  EXPECT_TRUE(status(6).fresh);
  EXPECT_TRUE(status(8).fresh);
  EXPECT_LE(master->stats().timeouts - timeouts, 1u)
      << "a missing device must not cost a timeout every cycle";
  pause();
  elbow.set_value("return_delay_time", 250);  // it lost power: factory settings again
  bus.add(elbow);
  resume();
  run(15);  // the probe pings it every 100 ms
  EXPECT_EQ(status(7).state, DeviceStatus::State::kOk);
  EXPECT_TRUE(status(7).fresh);
  EXPECT_FALSE(status(7).torque_on);
  EXPECT_EQ(sim_value(7, "return_delay_time"), 0);
  EXPECT_TRUE(any_event("id 7 (elbow): answers again after a reset"));
}

TEST_F(BusCycleOnSimBus, ADeviceThatOnlyLostTheLinkGoesOnAsItWas) {
  start_cycle();
  cycle->set_torque(true);
  run(2);
  pause();
  sim::SimulatedDevice elbow = *bus.device(7);  // torque on, configured
  bus.remove(7);
  resume();
  run(12);
  ASSERT_EQ(status(7).state, DeviceStatus::State::kMissing);
  pause();
  bus.add(elbow);
  resume();
  run(15);
  EXPECT_EQ(status(7).state, DeviceStatus::State::kOk);
  EXPECT_TRUE(status(7).torque_on);
  EXPECT_EQ(sim_value(7, "torque_enable"), 1);
  EXPECT_TRUE(any_event("id 7 (elbow): answers again with its settings kept, torque still on"));
  // It is driven again: a new goal reaches it.
  const std::vector<std::string> names{"elbow"};
  const std::vector<double> goal{0.1};
  cycle->goals().apply({0, names, goal, {}, {}}, now);
  run(3);
  EXPECT_EQ(sim_value(7, "goal_position"),
            cycle->goals().by_name("elbow")->conversion.position_command(0.1)->raw);
}

TEST_F(BusCycleOnSimBus, AMissingWheelHoldsTheOtherWheelsStillUntilItIsBack) {
  start_cycle();
  cycle->set_torque(true);
  drive_wheels();
  run(5);
  EXPECT_TRUE(cycle->wheels_driven());
  for (std::uint8_t id : {1, 2, 3, 4}) EXPECT_NE(sim_value(id, "goal_velocity"), 0) << int(id);
  pause();
  sim::SimulatedDevice wheel = *bus.device(1);  // torque on, configured: it only loses the link
  bus.remove(1);
  resume();
  run(12);
  ASSERT_EQ(status(1).state, DeviceStatus::State::kMissing);
  EXPECT_FALSE(cycle->wheels_driven());
  drive_wheels();  // the user drives on
  run(3);
  for (std::uint8_t id : {2, 3, 4})
    EXPECT_EQ(sim_value(id, "goal_velocity"), 0) << int(id) << ": three wheels must not drive";
  pause();
  bus.add(wheel);
  resume();
  run(15);  // the probe pings it every 100 ms
  ASSERT_EQ(status(1).state, DeviceStatus::State::kOk);
  EXPECT_TRUE(cycle->wheels_driven());
  drive_wheels();
  run(3);
  for (std::uint8_t id : {1, 2, 3, 4}) EXPECT_NE(sim_value(id, "goal_velocity"), 0) << int(id);
}

// A wheel and the elbow lose power while torque is on, and come back at factory settings. The
// wheel is configured and holds zero speed with torque on, so the base can drive again; the elbow
// stays off until asked.
TEST_F(BusCycleOnSimBus, AWheelBackFromAResetGetsItsTorqueAtZeroSpeedAndAnArmJointWaits) {
  start_cycle();
  cycle->set_torque(true);
  drive_wheels();
  run(5);
  pause();
  sim::SimulatedDevice wheel = *bus.device(2), elbow = *bus.device(7);
  bus.remove(2);
  bus.remove(7);
  resume();
  run(12);
  ASSERT_EQ(status(2).state, DeviceStatus::State::kMissing);
  ASSERT_EQ(status(7).state, DeviceStatus::State::kMissing);
  EXPECT_FALSE(cycle->wheels_driven());
  for (sim::SimulatedDevice* d : {&wheel, &elbow}) {  // power lost: factory settings, torque off
    d->set_value("return_delay_time", 250);
    d->set_value("torque_enable", 0);
  }
  wheel.set_value("goal_velocity", 0);
  pause();
  bus.add(wheel);
  bus.add(elbow);
  resume();
  run(25);  // each is pinged every 100 ms, and a reset is taken when two probes agree
  ASSERT_EQ(status(2).state, DeviceStatus::State::kOk);
  EXPECT_TRUE(status(2).torque_on);
  EXPECT_EQ(sim_value(2, "torque_enable"), 1);
  EXPECT_EQ(sim_value(2, "goal_velocity"), 0) << "held at zero speed, not at the last command";
  EXPECT_TRUE(
      any_event("id 2 (front_right_wheel): answers again after a reset, configured, torque on "
                "again at zero speed"));
  ASSERT_EQ(status(7).state, DeviceStatus::State::kOk);
  EXPECT_FALSE(status(7).torque_on);
  EXPECT_EQ(sim_value(7, "torque_enable"), 0);
  EXPECT_TRUE(
      any_event("id 7 (elbow): answers again after a reset, configured, torque off until asked"));
  EXPECT_TRUE(cycle->wheels_driven());
  drive_wheels();
  run(3);
  for (std::uint8_t id : {1, 2, 3, 4}) EXPECT_NE(sim_value(id, "goal_velocity"), 0) << int(id);
}

// A wheel whose link was lost long enough for its Bus Watchdog to fire: it stopped and refuses
// goals until the watchdog is cleared. Back with its settings kept, it must turn again, or the
// base would drive on three wheels.
TEST_F(BusCycleOnSimBus, AWheelWhoseBusWatchdogFiredWhileItWasMissingTurnsAgain) {
  start_cycle();
  cycle->set_torque(true);
  drive_wheels();
  run(5);
  pause();
  sim::SimulatedDevice wheel = *bus.device(2);
  bus.remove(2);
  resume();
  run(12);
  ASSERT_EQ(status(2).state, DeviceStatus::State::kMissing);
  // What it did meanwhile, unheard: after 100 ms of silence its watchdog stopped it.
  wheel.check_bus_watchdog(std::chrono::milliseconds(150));
  ASSERT_TRUE(wheel.bus_watchdog_fired());
  pause();
  bus.add(wheel);
  resume();
  run(15);
  ASSERT_EQ(status(2).state, DeviceStatus::State::kOk);
  EXPECT_TRUE(
      any_event("id 2 (front_right_wheel): answers again with its settings kept, torque still on"));
  drive_wheels();
  run(3);
  for (std::uint8_t id : {1, 2, 3, 4}) EXPECT_NE(sim_value(id, "goal_velocity"), 0) << int(id);
  EXPECT_GT(sim_value(2, "bus_watchdog"), 0) << "armed again";
}

TEST_F(BusCycleOnSimBus, AHardwareErrorCutsTorqueAndAWheelFaultStopsEveryWheel) {
  start_cycle();
  cycle->set_torque(true);
  drive_wheels();
  run(5);
  pause();
  bus.device(3)->raise_hardware_error(0x20);  // overload
  resume();
  run(3);
  EXPECT_EQ(status(3).state, DeviceStatus::State::kFault);
  EXPECT_EQ(status(3).hardware_error, 0x20);
  EXPECT_NE(status(3).problem.find("overload"), std::string::npos);
  EXPECT_FALSE(status(3).torque_on);
  EXPECT_EQ(sim_value(3, "torque_enable"), 0);
  for (std::uint8_t id : {1, 2, 4}) EXPECT_EQ(sim_value(id, "goal_velocity"), 0) << int(id);
  EXPECT_FALSE(cycle->wheels_driven());
  drive_wheels();  // the user drives on: the three stay still
  run(3);
  for (std::uint8_t id : {1, 2, 4}) EXPECT_EQ(sim_value(id, "goal_velocity"), 0) << int(id);
  EXPECT_TRUE(status(3).fresh) << "a servo in fault still reports where it is";
  EXPECT_EQ(status(6).state, DeviceStatus::State::kOk);
}

TEST_F(BusCycleOnSimBus, OverheatingCutsTheTorqueOfThatServoAlone) {
  start_cycle();
  cycle->set_torque(true);
  run(3);
  pause();
  bus.device(7)->raise_hardware_error(0x04);  // the elbow overheats
  resume();
  run(3);
  EXPECT_EQ(status(7).state, DeviceStatus::State::kFault);
  EXPECT_NE(status(7).problem.find("overheating"), std::string::npos) << status(7).problem;
  EXPECT_FALSE(status(7).torque_on);
  EXPECT_EQ(sim_value(7, "torque_enable"), 0);
  EXPECT_TRUE(status(6).torque_on) << "the shoulder is not at fault";
  EXPECT_EQ(sim_value(1, "torque_enable"), 1) << "an arm joint's fault does not stop the wheels";
}

TEST_F(BusCycleOnSimBus, ALinkThatStillDropsRepliesIsNotTakenForAReset) {
  // A servo that only lost the link, coming back on a link that still loses replies (a bus
  // starved of time): a read of the settings check that gets no reply must not be taken for a
  // reset, which would switch off the torque of a servo that was holding (a wheel, in the
  // navigation test, when the planner took the CPU for 2 s).
  start_cycle();
  cycle->set_torque(true);
  run(2);
  pause();
  sim::SimulatedDevice elbow = *bus.device(7);
  bus.remove(7);
  resume();
  run(12);
  ASSERT_EQ(status(7).state, DeviceStatus::State::kMissing);
  sim::BusLineServer::Faults lossy;
  lossy.corrupt_fraction = 0.1;  // about three replies in four fail their CRC
  lossy.seed = 11;
  server->set_faults(lossy);
  pause();
  bus.add(elbow);
  resume();
  for (int i = 0; i < 200 && status(7).state != DeviceStatus::State::kOk; ++i) run(1);
  server->set_faults({});
  EXPECT_EQ(status(7).state, DeviceStatus::State::kOk);
  EXPECT_TRUE(status(7).torque_on);
  EXPECT_EQ(sim_value(7, "torque_enable"), 1);
  EXPECT_FALSE(any_event("id 7 (elbow): answers again after a reset"));
  EXPECT_TRUE(any_event("id 7 (elbow): answers again with its settings kept, torque still on"));
}

TEST_F(BusCycleOnSimBus,
       RepliesLaterThanTheTimeoutAreStaleAndTheDevicesComeBackWhenTheyAreOnTimeAgain) {
  pause();
  for (std::uint8_t id = 1; id <= 15; ++id)
    bus.device(id)->set_value("present_position", 1000 + 37 * id);
  resume();
  start_cycle();
  run(3);
  for (std::uint8_t id = 1; id <= 15; ++id) ASSERT_TRUE(status(id).fresh) << int(id);
  // Every reply now arrives 5 ms after the master has given up on it.
  sim::BusLineServer::Faults late;
  late.extra_delay =
      std::chrono::duration_cast<std::chrono::microseconds>(options.reply_timeout) + 5ms;
  server->set_faults(late);
  run(15);
  for (std::uint8_t id = 1; id <= 15; ++id) {
    EXPECT_FALSE(status(id).fresh)
        << int(id) << ": a late reply must not count, nor the last value be repeated";
  }
  EXPECT_GT(master->stats().timeouts, 15u);
  server->set_faults({});
  // Missing devices are pinged every probe period (100 ms here) and configured again.
  for (int i = 0; i < 100; ++i) {
    run(1);
    bool all = true;
    for (std::uint8_t id = 1; id <= 15; ++id) all = all && status(id).fresh;
    if (all) break;
  }
  for (std::uint8_t id = 1; id <= 15; ++id) {
    ASSERT_TRUE(status(id).fresh) << int(id) << " state " << static_cast<int>(status(id).state)
                                  << ": " << status(id).problem;
    EXPECT_EQ(dcm::get_le(status(id).data, 6, 4), 1000u + 37 * id)
        << "a late reply was taken for a later read's";
  }
}

TEST_F(BusCycleOnSimBus, AnotherModelAtALayoutIdIsLeftAlone) {
  pause();
  bus.remove(14);
  bus.add(sim::SimulatedDevice(dcm::imu_module(), 14));
  resume();
  start_cycle();
  EXPECT_EQ(status(14).state, DeviceStatus::State::kWrongModel);
  run(3);
  EXPECT_FALSE(status(14).fresh);
  EXPECT_EQ(std::count(cycle->plan().state_servos.begin(), cycle->plan().state_servos.end(), 14),
            0);
}

TEST_F(BusCycleOnSimBus, CorruptedRepliesAreStaleNeverRepeated) {
  // Every servo at rest at a position of its own: any value that is not that one was corrupted.
  pause();
  for (std::uint8_t id = 1; id <= 15; ++id)
    bus.device(id)->set_value("present_position", 1000 + 37 * id);
  resume();
  start_cycle();
  sim::BusLineServer::Faults faults;
  faults.corrupt_fraction = 0.02;
  faults.seed = 3;
  server->set_faults(faults);
  std::size_t fresh = 0, stale = 0;
  for (int i = 0; i < 200; ++i) {
    run(1);
    for (std::uint8_t id = 1; id <= 15; ++id) {
      const DeviceStatus& d = status(id);
      if (!d.fresh) {
        ++stale;
        continue;
      }
      ++fresh;
      ASSERT_EQ(d.data.size(), 10u);
      ASSERT_EQ(dcm::get_le(d.data, 6, 4), 1000u + 37 * id) << "a corrupted position got through";
      ASSERT_EQ(dcm::get_le(d.data, 2, 4), 0u) << "a corrupted velocity got through";
    }
  }
  EXPECT_GT(stale, 50u) << "2 % of the bytes corrupted must cost some replies";
  EXPECT_GT(fresh, 1500u);  // a 21-byte reply survives 2 % corruption about 65 % of the time
  EXPECT_GT(master->stats().crc_errors, 0u);
  for (std::uint8_t id = 1; id <= 15; ++id)
    EXPECT_EQ(status(id).state, DeviceStatus::State::kOk) << int(id);
}

// Every instruction of Protocol 2.0, sent by the DCM's master through the pty and answered by the
// simulated servos as an MX-106(2.0) would.
TEST_F(BusCycleOnSimBus, EveryInstructionThroughThePty) {
  // The reply of device `id`; a generous timeout, as a loaded machine may delay the simulator.
  auto one = [&](const dcm::Packet& p, std::uint8_t id) {
    const std::uint8_t ids[] = {id};
    const auto reply = master->transact(p, ids, 50ms).front();
    if (!reply) throw std::runtime_error("no reply from " + std::to_string(id));
    return *reply;
  };
  auto le = [](std::uint32_t v, std::size_t n) {
    std::vector<std::uint8_t> out;
    dcm::put_le(out, v, n);
    return out;
  };
  EXPECT_EQ(dcm::get_le(one(dcm::ping(6), 6).data, 0, 2), 321u);
  EXPECT_EQ(one(dcm::write(6, 116, le(1500, 4)), 6).error, dcm::ErrorNumber::kNone);
  EXPECT_EQ(dcm::get_le(one(dcm::read(6, 116, 4), 6).data, 0, 4), 1500u);
  EXPECT_EQ(one(dcm::reg_write(6, 116, le(1600, 4)), 6).error, dcm::ErrorNumber::kNone);
  EXPECT_EQ(dcm::get_le(one(dcm::read(6, 116, 4), 6).data, 0, 4), 1500u);  // not yet
  EXPECT_EQ(one(dcm::action(6), 6).error, dcm::ErrorNumber::kNone);
  EXPECT_EQ(dcm::get_le(one(dcm::read(6, 116, 4), 6).data, 0, 4), 1600u);
  EXPECT_EQ(one(dcm::action(6), 6).error, dcm::ErrorNumber::kInstruction);  // nothing registered
  EXPECT_EQ(one(dcm::write(6, 132, le(0, 4)), 6).error, dcm::ErrorNumber::kAccess);  // read only
  EXPECT_EQ(one(dcm::write(6, 64, le(2, 1)), 6).error, dcm::ErrorNumber::kDataRange);
  EXPECT_EQ(one(dcm::write(6, 117, le(0, 1)), 6).error, dcm::ErrorNumber::kDataLength);  // mid-item
  EXPECT_EQ(one(dcm::write(6, 104, le(2000, 4)), 6).error, dcm::ErrorNumber::kDataRange);
  one(dcm::write(6, 11, le(1, 1)), 6);  // velocity mode
  EXPECT_EQ(one(dcm::write(6, 104, le(500, 4)), 6).error,
            dcm::ErrorNumber::kDataLimit);  // > velocity limit 210
  one(dcm::write(6, 64, le(1, 1)), 6);
  EXPECT_EQ(one(dcm::write(6, 11, le(3, 1)), 6).error,
            dcm::ErrorNumber::kAccess);  // EEPROM, torque on
  one(dcm::write(6, 64, le(0, 1)), 6);
  const std::vector<dcm::SyncWriteEntry> sw{{6, le(3, 1)}, {7, le(1, 1)}};
  master->send(dcm::sync_write(11, 1, sw));
  const std::uint8_t pair[] = {6, 7};
  const auto modes = master->transact(dcm::sync_read(11, 1, pair), pair, 50ms);
  ASSERT_TRUE(modes[0] && modes[1]);
  EXPECT_EQ(modes[0]->data[0], 3);
  EXPECT_EQ(modes[1]->data[0], 1);
  const std::vector<dcm::BulkWriteEntry> bw{{6, 65, {1}}, {7, 116, le(3000, 4)}};
  master->send(dcm::bulk_write(bw));
  const std::vector<dcm::BulkReadEntry> br{{6, 65, 1}, {7, 116, 4}};
  const auto bulk = master->transact(dcm::bulk_read(br), pair, 50ms);
  ASSERT_TRUE(bulk[0] && bulk[1]);
  EXPECT_EQ(bulk[0]->data[0], 1);
  EXPECT_EQ(dcm::get_le(bulk[1]->data, 0, 4), 3000u);
  EXPECT_EQ(one(dcm::clear_multi_turn(6), 6).error, dcm::ErrorNumber::kNone);
  EXPECT_EQ(one(dcm::factory_reset(7, 0x02), 7).error, dcm::ErrorNumber::kNone);
  EXPECT_EQ(one(dcm::read(7, 11, 1), 7).data[0], 3);  // mode back to the factory's position mode
  EXPECT_EQ(one(dcm::reboot(6), 6).error, dcm::ErrorNumber::kNone);
  EXPECT_EQ(one(dcm::read(6, 65, 1), 6).data[0], 0);  // RAM cleared by the reboot
  const std::uint8_t broadcast[] = {dcm::kBroadcastId};
  EXPECT_EQ(master->transact(dcm::write(dcm::kBroadcastId, 65, le(1, 1)), broadcast, 20ms).front(),
            std::nullopt);  // never answered
  EXPECT_EQ(one(dcm::read(7, 65, 1), 7).data[0], 1);
}

}  // namespace
