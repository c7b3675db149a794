// The DCM's bus cycle (mavi::dcm::BusCycle) against the simulated bus over a real pty: start-up
// configuration, torque, commands reaching the servos and the wheel watchdog. Its faults and their
// recovery: dcm_bus_faults_test.cpp.
#include "bus_cycle_on_sim_bus.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;
using dcm::DeviceStatus;

TEST_F(BusCycleOnSimBus, StartUpConfiguresEveryDeviceFromTheLayout) {
  pause();
  for (const auto& d : layout.devices)
    bus.device(d.id)->set_value("return_delay_time", 250);  // factory value
  resume();
  dcm::BusCycle& c = start_cycle();
  EXPECT_TRUE(report.events.empty()) << report.events.front();
  for (const auto& d : c.devices())
    EXPECT_EQ(d.state, DeviceStatus::State::kOk) << d.spec->role << ": " << d.problem;
  pause();
  for (const auto& spec : layout.devices) {
    sim::SimulatedDevice& device = *bus.device(spec.id);
    EXPECT_EQ(device.value("return_delay_time"), 0) << spec.role;
    EXPECT_EQ(device.value("torque_enable"), 0) << spec.role;
    if (!spec.is_servo()) continue;
    EXPECT_EQ(device.value("operating_mode"), static_cast<int>(*spec.mode)) << spec.role;
    // The velocity limit: the joint's in the robot description, through the servo's gear.
    const dcm::JointLimits& joint = dcm::limits_of(limits, spec);
    const auto limit =
        std::llabs(dcm::JointConversion(spec, joint).velocity_command(joint.velocity)->raw);
    EXPECT_EQ(device.value("velocity_limit"), limit) << spec.role;
  }
  // The head's tilt: ±0.8 rad (mavi.urdf) about the encoder centre.
  EXPECT_EQ(bus.device(14)->value("min_position_limit"), 2048 - 522);
  EXPECT_EQ(bus.device(14)->value("max_position_limit"), 2048 + 522);
  resume();
  EXPECT_LE(c.full_layout_budget().utilization, 0.7);
}

TEST_F(BusCycleOnSimBus, EveryCycleReadsEveryServoAndTheModulesInTurn) {
  start_cycle();
  std::map<std::uint8_t, int> fresh;
  for (int i = 0; i < 8; ++i) {
    run(1);
    for (const auto& d : cycle->devices()) fresh[d.spec->id] += d.fresh;
  }
  for (std::uint8_t id = 1; id <= 15; ++id) EXPECT_EQ(fresh[id], 8) << int(id);
  for (std::uint8_t id : {20, 21, 50}) EXPECT_EQ(fresh[id], 8) << int(id);
  for (std::uint8_t id = 30; id <= 41; ++id) EXPECT_EQ(fresh[id], 2) << int(id);
  EXPECT_NEAR(last.utilization, 0.546, 0.01);  // torque off: no goals written
  EXPECT_EQ(master->stats().timeouts, 0u);
  EXPECT_TRUE(status(5).voltage_v.has_value() || status(1).voltage_v.has_value());
}

TEST_F(BusCycleOnSimBus, TorqueOnHoldsEveryJointWhereItIsThenCommandsMoveIt) {
  pause();
  bus.device(7)->set_value("present_position", 2048 + 300);
  bus.device(7)->set_value("goal_position", 100);  // a stale goal from before: must not be obeyed
  resume();
  start_cycle();
  run(2);
  const double elbow = joint_position(7);
  EXPECT_TRUE(cycle->set_torque(true).empty());
  EXPECT_EQ(sim_value(7, "torque_enable"), 1);
  EXPECT_EQ(sim_value(7, "goal_position"), 2048 + 300);
  run(30);
  EXPECT_NEAR(joint_position(7), elbow, 1e-9);
  const std::vector<std::string> names{"elbow"};
  const std::vector<double> goal{0.2};
  EXPECT_EQ(cycle->goals().apply({0, names, goal, {}, {}}, now).accepted, 1u);
  run(150);  // 1.5 s: 0.27 rad at up to 2 rad/s
  EXPECT_NEAR(joint_position(7), 0.2, 0.01);
  cycle->set_torque(false);
  EXPECT_EQ(sim_value(7, "torque_enable"), 0);
}

// The adapter gone between two cycles (the pty's other side closed): a torque change cannot reach
// the servos, and the DCM must not believe it did.
TEST_F(BusCycleOnSimBus, ATorqueOffThePortRefusesLeavesTheServosKnownOnAndTheWheelsAskedToStop) {
  start_cycle();
  EXPECT_TRUE(cycle->set_torque(true).empty());
  drive_wheels();
  run(2);
  ASSERT_NE(cycle->goals().by_id(1)->goal.value_or(0), 0);  // driving
  pause();
  server.reset();
  EXPECT_THROW(cycle->set_torque(false), serial::SerialError);
  for (const auto& d : cycle->devices()) {
    if (d.spec->is_servo()) {
      EXPECT_TRUE(d.torque_on) << d.spec->role;
    }
  }
  for (const auto& g : cycle->goals().servos()) {
    if (g.velocity_joint()) {
      EXPECT_EQ(g.goal.value_or(-1), 0) << g.spec->role;
    }
  }
}

TEST_F(BusCycleOnSimBus, ATorqueOnThePortRefusesLeavesTheServosKnownOff) {
  start_cycle();
  run(2);
  pause();
  server.reset();
  EXPECT_THROW(cycle->set_torque(true), serial::SerialError);
  for (const auto& d : cycle->devices()) EXPECT_FALSE(d.torque_on) << d.spec->role;
}

TEST_F(BusCycleOnSimBus, WheelsStopWhenTheirCommandsStop) {
  start_cycle();
  cycle->set_torque(true);
  const std::vector<std::string> names{"front_left_wheel", "front_right_wheel"};
  const std::vector<double> speed{2.0, 2.0};
  cycle->goals().apply({1, names, {}, speed, {}}, now);
  run(10);
  EXPECT_GT(sim_value(1, "goal_velocity"), 0);
  EXPECT_LT(sim_value(2, "goal_velocity"), 0);  // mirrored
  run(15);                                      // 250 ms without a command
  EXPECT_EQ(sim_value(1, "goal_velocity"), 0);
  EXPECT_EQ(sim_value(2, "goal_velocity"), 0);
  EXPECT_TRUE(any_event("watchdog"));
}

TEST_F(BusCycleOnSimBus, ServosStopByThemselvesWhenTheDcmFallsSilentAndResumeWhenItIsBack) {
  start_cycle();
  cycle->set_torque(true);
  EXPECT_EQ(sim_value(1, "bus_watchdog"), 5);  // 100 ms
  const std::vector<std::string> names{"front_left_wheel"};
  const std::vector<double> speed{2.0};
  cycle->goals().apply({1, names, {}, speed, {}}, now);
  run(5);
  const auto driving = sim_value(1, "goal_velocity");
  EXPECT_GT(driving, 0);
  std::this_thread::sleep_for(300ms);  // the DCM hangs: nothing on the bus
  EXPECT_EQ(sim_value(1, "goal_velocity"), 0);
  EXPECT_EQ(sim_value(1, "bus_watchdog"), -1);
  now += 300ms;
  cycle->goals().apply({1, names, {}, speed, {}},
                       now + options.period);  // the user is still driving
  run(3);
  EXPECT_TRUE(any_event("bus watchdogs stopped them"));
  EXPECT_EQ(sim_value(1, "bus_watchdog"), 5);
  EXPECT_EQ(sim_value(1, "goal_velocity"), driving);
}

}  // namespace
