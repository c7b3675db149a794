// mavi::Ptru on a simulated clock, in one process: the endpoints it creates are the ports its
// description declares, and joint_commands goes out only while the HMD is followed (ptru/state
// every cycle), as describe() says; the emergency stop holds the head where it is measured.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "mavi_msgs/msg/PtruState.hpp"
#include "sensor_msgs/msg/JointState.hpp"

namespace mavi::ptru {
namespace {

using namespace std::chrono_literals;

class PtruTest : public ::testing::Test {
 protected:
  // The parameters' defaults (params/sim.yaml gives it none), but a predictor that holds the last
  // sample, so that the command is the HMD's orientation itself.
  void SetUp() override {
    runtime = mavi::testing::in_process_runtime(clock);
    mavi::testing::add_component(*runtime, "mavi::Ptru", "ptru",
                                 {{"predictor", std::string("hold")}});
    auto& ctx = runtime->create_context("test");
    hmd = ctx.create_publisher<geometry_msgs::msg::QuaternionStamped>("hmd/orientation",
                                                                      Qos::sensor_data());
    commands_sub = ctx.create_subscription<mavi_msgs::msg::JointCommand>(
        "joint_commands", Qos::reliable(10),
        [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) { commands.push_back(*m); });
    state_sub = ctx.create_subscription<mavi_msgs::msg::PtruState>(
        "ptru/state", Qos::sensor_data(),
        [this](std::shared_ptr<const mavi_msgs::msg::PtruState>) { ++states; });
    joint_states =
        ctx.create_publisher<sensor_msgs::msg::JointState>("joint_states", Qos::sensor_data());
    estop = ctx.create_publisher<std_msgs::msg::Bool>(kEmergencyStopTopic, emergency_stop_qos());
    runtime->start(false);
  }
  void TearDown() override { runtime->stop(); }

  void publish_hmd(const Eigen::Quaterniond& q) {
    geometry_msgs::msg::QuaternionStamped m;
    stamp(m.header(), clock->now(), "base_link");
    m.quaternion().w(q.w());
    m.quaternion().x(q.x());
    m.quaternion().y(q.y());
    m.quaternion().z(q.z());
    hmd->publish(m);
  }
  void run_for(Duration d) { mavi::testing::run_for(*runtime, *clock, d); }
  void publish_joints(const PtruAngles& a) {
    sensor_msgs::msg::JointState m;
    stamp(m.header(), clock->now(), "");
    m.name({"ptru_pan", "ptru_tilt", "ptru_roll"});
    m.position({a.pan, a.tilt, a.roll});
    joint_states->publish(m);
  }
  void emergency_stop(bool engaged) {
    std_msgs::msg::Bool m;
    m.data(engaged);
    estop->publish(m);
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(20)));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<geometry_msgs::msg::QuaternionStamped>> hmd;
  std::shared_ptr<Subscription<mavi_msgs::msg::JointCommand>> commands_sub;
  std::shared_ptr<Subscription<mavi_msgs::msg::PtruState>> state_sub;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joint_states;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> estop;
  std::vector<mavi_msgs::msg::JointCommand> commands;
  std::size_t states = 0;
};

TEST_F(PtruTest, CreatesExactlyTheEndpointsItsDescriptionDeclares) {
  EXPECT_EQ(mavi::testing::context_of(*runtime, "ptru").endpoints().size(), 6u);
  EXPECT_EQ(mavi::testing::endpoint_mismatches_of(*runtime, "ptru"), "");
}

TEST_F(PtruTest, CommandsTheJointsOnlyWhileFollowingTheHmdAndReportsEveryCycle) {
  run_for(200ms);
  EXPECT_TRUE(commands.empty()) << "no HMD yet: the head holds, nothing is sent";
  EXPECT_GE(states, 19u);
  const PtruAngles wanted{0.3, 0.1, -0.05};
  for (int k = 0; k < 20; ++k) {
    publish_hmd(orientation_of(wanted));
    run_for(10ms);
  }
  ASSERT_GE(commands.size(), 15u) << "at rate_hz while the HMD is there";
  const auto& last = commands.back();
  ASSERT_EQ(last.name(), (std::vector<std::string>{"ptru_pan", "ptru_tilt", "ptru_roll"}));
  ASSERT_EQ(last.position().size(), 3u);
  EXPECT_NEAR(last.position()[0], wanted.pan, 1e-6);
  EXPECT_NEAR(last.position()[1], wanted.tilt, 1e-6);
  EXPECT_NEAR(last.position()[2], wanted.roll, 1e-6);
  // The HMD falls silent: after hmd_timeout_s (0.5 s) the head holds and the commands stop.
  run_for(600ms);
  const std::size_t sent = commands.size();
  const std::size_t reported = states;
  run_for(300ms);
  EXPECT_EQ(commands.size(), sent);
  EXPECT_GE(states - reported, 29u) << "ptru/state goes on";
}

// The emergency stop: one goal at the angles the head is measured at (not the last goal, which
// leads it), then nothing while the HMD goes on moving; after the release it follows again.
TEST_F(PtruTest, TheEmergencyStopHoldsTheHeadWhereItIsUntilReleased) {
  const PtruAngles wanted{0.3, 0.1, -0.05}, measured{0.25, 0.08, -0.04}, later{-0.4, 0.2, 0.0};
  for (int k = 0; k < 20; ++k) {
    publish_hmd(orientation_of(wanted));
    publish_joints(measured);
    run_for(10ms);
  }
  ASSERT_GE(commands.size(), 15u);
  emergency_stop(true);
  const std::size_t before = commands.size();
  const std::size_t reported = states;
  for (int k = 0; k < 100; ++k) {
    publish_hmd(orientation_of(later));
    run_for(10ms);
  }
  // The cycle due at the same step may run before the message is taken: one follow goal more.
  ASSERT_GE(commands.size(), before + 1);
  ASSERT_LE(commands.size(), before + 2);
  const auto& hold = commands.back();  // the hold goal, once: nothing after it
  ASSERT_EQ(hold.position().size(), 3u);
  EXPECT_NEAR(hold.position()[0], measured.pan, 1e-9);
  EXPECT_NEAR(hold.position()[1], measured.tilt, 1e-9);
  EXPECT_NEAR(hold.position()[2], measured.roll, 1e-9);
  EXPECT_GE(states - reported, 99u) << "ptru/state goes on";
  emergency_stop(false);
  for (int k = 0; k < 10; ++k) {
    publish_hmd(orientation_of(later));
    run_for(10ms);
  }
  ASSERT_GE(commands.size(), before + 1 + 8) << "following again";
  EXPECT_NEAR(commands.back().position()[0], later.pan, 1e-6);
  EXPECT_NEAR(commands.back().position()[1], later.tilt, 1e-6);
}

}  // namespace
}  // namespace mavi::ptru
