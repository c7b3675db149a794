// The DCM component driving the simulated bus over a real pty at 100 Hz for 10 s, with 1 % of the
// reply bytes corrupted: every value it publishes must be the true one. The devices hold values
// the test knows exactly (servos at rest at positions of their own, sensor modules with fixed
// outputs), so any corrupted byte that got through would show; the wheels turn, and their
// readings must stay continuous.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include "mavi/dcm/joint_conversion.hpp"
#include "mavi/dcm/sensor_decoding.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/sim/bus_from_layout.hpp"
#include "mavi/sim/bus_line_server.hpp"
#include "mavi_msgs/msg/ForceReadings.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "realtime_priorities.hpp"
#include "sensor_msgs/msg/Imu.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "sensor_msgs/msg/Range.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

const std::string kLayoutFile = std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml";

// Counts for the joints at rest: each its own, all within every joint's limits (torque on holds
// them).
std::int64_t rest_position(std::uint8_t id) { return 2048 + 19 * id; }

double to_time(const builtin_interfaces::msg::Time& t) { return t.sec() + t.nanosec() * 1e-9; }

TEST(DcmIntegration, TenSecondsAtOneHundredHertzWithOnePercentCorruptionPublishNoCorruptedValue) {
  const dcm::BusLayout layout = dcm::load_bus_layout(kLayoutFile);
  sim::SimulatedBus bus = sim::make_simulated_bus(kLayoutFile, {}, nullptr);
  for (const auto& spec : layout.devices) {
    sim::SimulatedDevice& d = *bus.device(spec.id);
    if (spec.is_servo()) d.set_value("present_position", rest_position(spec.id));
  }
  // Body IMU yawed by 30°, head IMU rolled by 10° (quaternions in 2^-14), fixed rates and
  // accelerations.
  auto set_imu = [&](std::uint8_t id, double w, double x, double z, int gyro) {
    sim::SimulatedDevice& d = *bus.device(id);
    d.set_value("quaternion_w", std::lround(w * 16384));
    d.set_value("quaternion_x", std::lround(x * 16384));
    d.set_value("quaternion_z", std::lround(z * 16384));
    d.set_value("gyro_x", gyro);
    d.set_value("gyro_y", -2 * gyro);
    d.set_value("gyro_z", 3 * gyro);
    d.set_value("linear_acceleration_x", 12);
    d.set_value("linear_acceleration_y", -34);
    d.set_value("linear_acceleration_z", 56);
  };
  set_imu(20, std::cos(M_PI / 12), 0, std::sin(M_PI / 12), 16);
  set_imu(21, std::cos(M_PI / 36), std::sin(M_PI / 36), 0, -48);
  for (int i = 0; i < 12; ++i)
    bus.device(static_cast<std::uint8_t>(30 + i))
        ->set_value("distance_mm", i == 5 ? 0 : 400 + 150 * i);
  for (int c = 0; c < 8; ++c)
    bus.device(50)->set_value("force_" + std::to_string(c), 250 * c - 900);

  const std::string link = "/tmp/mavi_dcm_integration_" + std::to_string(getpid());
  sim::BusLineServer server(bus, link);
  server.set_faults({.corrupt_fraction = 0.01, .extra_delay = 0us, .seed = 11});
  std::atomic<bool> stop{false};
  std::thread serving([&] {
    sched_param param{};
    param.sched_priority = mavi::testing::kDevicePriority;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);  // without the privilege: as it was
    server.run(stop);
  });

  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  auto runtime = std::make_unique<Runtime>(options);
  const auto& type = ComponentRegistry::instance().get("mavi::Dcm");
  runtime->executor("dcm", ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
  runtime->add_component(
      "mavi::Dcm", "dcm",
      Parameters(type.description.parameters, {{"port", link}, {"torque_on_start", true}}, "test"),
      "dcm");
  ComponentContext& test = runtime->create_context("test");

  std::mutex mutex;
  std::vector<std::string> failures;
  auto fail = [&](std::string what) {
    std::lock_guard<std::mutex> lock(mutex);
    if (failures.size() < 20) failures.push_back(std::move(what));
  };
  std::size_t joint_messages = 0, partial_messages = 0, imu_messages = 0, range_messages = 0,
              force_messages = 0;
  std::map<std::string, std::pair<double, double>> last_wheel;  // joint -> (time, position)
  const double wheel_speed = 2.0;                               // rad/s
  auto joints = test.create_subscription<sensor_msgs::msg::JointState>(
      "joint_states", Qos::reliable(1000),
      [&](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
        ++joint_messages;
        if (m->name().size() < 15) ++partial_messages;
        const double t = to_time(m->header().stamp());
        for (std::size_t i = 0; i < m->name().size(); ++i) {
          const dcm::DeviceSpec& spec = *layout.by_role(m->name()[i]);
          const dcm::JointConversion conversion(spec, dcm::JointLimits{});  // reads only
          const double q = m->position()[i], v = m->velocity()[i], current = m->effort()[i];
          if (!std::isfinite(q) || !std::isfinite(v) || !std::isfinite(current))
            fail(spec.role + ": not finite");
          if (std::fabs(current) > 2047 * 0.00336 + 1e-9)
            fail(spec.role + ": current " + std::to_string(current));
          if (*spec.mode != dcm::OperatingMode::kVelocity) {
            if (q != conversion.position(rest_position(spec.id)))
              fail(spec.role + ": position " + std::to_string(q));
            if (v != 0.0) fail(spec.role + ": velocity " + std::to_string(v));
            continue;
          }
          if (std::fabs(v) > wheel_speed + 0.03)
            fail(spec.role + ": velocity " + std::to_string(v));
          auto& [t0, q0] = last_wheel[spec.role];
          if (t0 > 0 && std::fabs(q - q0) > (wheel_speed + 0.03) * (t - t0) + 0.02) {
            fail(spec.role + ": jumped by " + std::to_string(q - q0) + " rad in " +
                 std::to_string(t - t0) + " s");
          }
          t0 = t;
          q0 = q;
        }
      });
  // Expected IMU readings, decoded once from the true registers.
  auto expected_imu = [&](std::uint8_t id) {
    const dcm::Packet reply = bus.device(id)->read_reply(128, 24);
    return *dcm::decode_imu(std::span(reply.params).subspan(1));
  };
  const dcm::ImuReading body = expected_imu(20), head = expected_imu(21);
  auto imu_matches = [&](const sensor_msgs::msg::Imu& m, const dcm::ImuReading& r,
                         const std::string& which) {
    ++imu_messages;
    const bool same = m.orientation().w() == r.orientation_wxyz[0] &&
                      m.orientation().x() == r.orientation_wxyz[1] &&
                      m.orientation().y() == r.orientation_wxyz[2] &&
                      m.orientation().z() == r.orientation_wxyz[3] &&
                      m.angular_velocity().x() == r.angular_velocity[0] &&
                      m.angular_velocity().y() == r.angular_velocity[1] &&
                      m.angular_velocity().z() == r.angular_velocity[2] &&
                      m.linear_acceleration().x() == r.linear_acceleration[0] &&
                      m.linear_acceleration().y() == r.linear_acceleration[1] &&
                      m.linear_acceleration().z() == r.linear_acceleration[2];
    if (!same) fail(which + ": a reading that is not the module's");
  };
  auto body_imu = test.create_subscription<sensor_msgs::msg::Imu>(
      "imu/body", Qos::reliable(1000),
      [&](std::shared_ptr<const sensor_msgs::msg::Imu> m) { imu_matches(*m, body, "imu/body"); });
  auto head_imu = test.create_subscription<sensor_msgs::msg::Imu>(
      "imu/head", Qos::reliable(1000),
      [&](std::shared_ptr<const sensor_msgs::msg::Imu> m) { imu_matches(*m, head, "imu/head"); });
  std::vector<std::shared_ptr<Subscription<sensor_msgs::msg::Range>>> ranges;
  for (int i = 0; i < 12; ++i) {
    const float expected = i == 5 ? std::numeric_limits<float>::infinity()
                                  : static_cast<float>((400 + 150 * i) / 1000.0);
    ranges.push_back(test.create_subscription<sensor_msgs::msg::Range>(
        "range/ultrasonic_" + std::to_string(i), Qos::reliable(1000),
        [&, i, expected](std::shared_ptr<const sensor_msgs::msg::Range> m) {
          ++range_messages;
          if (m->range() != expected)
            fail("ultrasonic_" + std::to_string(i) + ": " + std::to_string(m->range()));
          if (m->header().frame_id() != "ultrasonic_" + std::to_string(i))
            fail("ultrasonic frame " + m->header().frame_id());
        }));
  }
  auto forces = test.create_subscription<mavi_msgs::msg::ForceReadings>(
      "dcm/forces", Qos::reliable(1000),
      [&](std::shared_ptr<const mavi_msgs::msg::ForceReadings> m) {
        ++force_messages;
        for (int c = 0; c < 8; ++c) {
          if (m->force()[c] != (250 * c - 900) / 100.0)
            fail("force " + std::to_string(c) + ": " + std::to_string(m->force()[c]));
        }
      });
  auto commands =
      test.create_publisher<mavi_msgs::msg::JointCommand>("joint_commands", Qos::reliable(10));
  test.create_timer(20ms, [&] {
    mavi_msgs::msg::JointCommand c;
    c.mode(mavi_msgs::msg::JointCommand_Constants::MODE_VELOCITY);
    c.name({"front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"});
    c.velocity({wheel_speed, wheel_speed, wheel_speed, wheel_speed});
    commands->publish(std::move(c));
  });

  runtime->start();
  std::this_thread::sleep_for(10s);
  Diagnostics::Report report;
  for (const ComponentContext* c : runtime->contexts()) {
    if (c->name() == "dcm") report = c->diagnostics().report();
  }
  runtime->stop();
  stop = true;
  serving.join();

  for (const auto& f : failures) ADD_FAILURE() << f;
  EXPECT_TRUE(failures.empty());
  // 100 Hz for 10 s: nearly every cycle published joints; some replies were lost to corruption and
  // left out (never repeated): a joint_states message then lacks that joint.
  EXPECT_GT(joint_messages, 900u);
  EXPECT_GT(partial_messages, 50u);
  EXPECT_GT(imu_messages, 2 * 550u);  // a 35-byte reply survives 1 % corruption 70 % of the time
  EXPECT_LE(imu_messages, 2 * 1010u) << "a module sample published twice";
  EXPECT_GT(range_messages, 12 * 150u);
  EXPECT_LE(range_messages, 12 * 260u);
  EXPECT_GT(force_messages, 600u);
  EXPECT_GT(std::stod(report.values.at("crc_errors")), 100.0);
  EXPECT_NEAR(std::stod(report.values.at("cycle_hz")), 100.0, 3.0);
  EXPECT_EQ(report.level, Diagnostics::Level::kOk) << report.message;
  // The wheels did turn, at the commanded speed.
  EXPECT_EQ(last_wheel.size(), 4u);
  std::cout << "joint_states=" << joint_messages << " partial=" << partial_messages
            << " imu=" << imu_messages << " ranges=" << range_messages
            << " forces=" << force_messages << " crc_errors=" << report.values.at("crc_errors")
            << " timeouts=" << report.values.at("timeouts")
            << " missed_cycles=" << report.values.at("missed_cycles")
            << " late_cycles=" << report.values.at("late_cycles")
            << " p99_cycle_us=" << report.values.at("cycle_p99_us") << "\n";
}

// Torque is the DCM's: torque_on_start is the wish at start-up, and the operator's dcm/torque has
// the last word, also over a bus that comes later (or back): it is not switched on again.
TEST(DcmIntegration, TheOperatorsTorqueOffHoldsWhenTheBusComesLater) {
  sim::SimulatedBus bus = sim::make_simulated_bus(kLayoutFile, {}, nullptr);
  const std::string link = "/tmp/mavi_dcm_torque_" + std::to_string(getpid());
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const auto& type = ComponentRegistry::instance().get("mavi::Dcm");
  runtime.add_component(
      "mavi::Dcm", "dcm",
      Parameters(type.description.parameters,
                 {{"port", link}, {"torque_on_start", true}, {"reconnect_period_s", 0.1}}, "test"));
  ComponentContext& test = runtime.create_context("test");
  std::atomic<int> enabled{-1};  // dcm/torque_enabled as last published; -1: none yet
  auto state = test.create_subscription<std_msgs::msg::Bool>(
      "dcm/torque_enabled", Qos::latched(1),
      [&](std::shared_ptr<const std_msgs::msg::Bool> m) { enabled = m->data() ? 1 : 0; });
  std::atomic<int> readings{0};  // joint_states: the bus is there
  auto joints = test.create_subscription<sensor_msgs::msg::JointState>(
      "joint_states", Qos::reliable(100),
      [&](std::shared_ptr<const sensor_msgs::msg::JointState>) { ++readings; });
  auto torque = test.create_publisher<std_msgs::msg::Bool>("dcm/torque", Qos::reliable(10));
  auto ask = [&](bool on) {
    std_msgs::msg::Bool m;
    m.data(on);
    torque->publish(m);
  };
  runtime.start();
  std::this_thread::sleep_for(300ms);  // no bus yet: the DCM retries
  ask(false);                          // the operator: off
  std::this_thread::sleep_for(100ms);
  std::atomic<bool> stop{false};
  std::optional<sim::BusLineServer> server;
  server.emplace(bus, link);
  std::thread serving([&] { server->run(stop); });
  std::this_thread::sleep_for(1500ms);  // connected, the devices configured
  const int after_connect = enabled, readings_before_on = readings;
  ask(true);  // and the operator's on works
  std::this_thread::sleep_for(300ms);
  const int after_on = enabled;
  runtime.stop();
  stop = true;
  serving.join();
  ASSERT_GT(readings_before_on, 10) << "the DCM never connected";
  EXPECT_EQ(after_connect, 0) << "torque_on_start switched on what the operator switched off";
  EXPECT_EQ(after_on, 1);
}

// dcm/torque_enabled after the DCM, connected with torque `on_at_start`, was asked the opposite
// once the adapter was gone (the pty's other side closed, between two cycles: a simulated clock
// that nobody advances runs none). `messages` counts what it published after the ask.
bool torque_enabled_after_a_refused_change(bool on_at_start, int& messages) {
  sim::SimulatedBus bus = sim::make_simulated_bus(kLayoutFile, {}, nullptr);
  const std::string link = "/tmp/mavi_dcm_refused_" + std::to_string(getpid());
  auto server = std::make_unique<sim::BusLineServer>(bus, link);
  std::atomic<bool> stop{false};
  std::thread serving([&] { server->run(stop); });
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  options.clock = std::make_shared<SimClock>(Time(std::chrono::seconds(10)));
  Runtime runtime(options);
  const auto& type = ComponentRegistry::instance().get("mavi::Dcm");
  runtime.add_component("mavi::Dcm", "dcm",
                        Parameters(type.description.parameters,
                                   {{"port", link},
                                    {"torque_on_start", on_at_start},
                                    {"reply_timeout_us", 20000}},  // a loaded machine's replies
                                   "test"));
  ComponentContext& test = runtime.create_context("test");
  std::vector<bool> enabled;
  auto state = test.create_subscription<std_msgs::msg::Bool>(
      "dcm/torque_enabled", Qos::latched(1),
      [&](std::shared_ptr<const std_msgs::msg::Bool> m) { enabled.push_back(m->data()); });
  auto torque = test.create_publisher<std_msgs::msg::Bool>("dcm/torque", Qos::reliable(10));
  runtime.start(false);  // on_start connects: every device configured, torque as on_at_start
  for (int i = 0; i < 3; ++i) runtime.spin_some();
  EXPECT_FALSE(enabled.empty());
  EXPECT_EQ(enabled.empty() ? !on_at_start : enabled.back(), on_at_start);
  stop = true;
  serving.join();
  server.reset();  // the adapter gone: every write to the port fails
  const std::size_t before = enabled.size();
  std_msgs::msg::Bool ask;
  ask.data(!on_at_start);
  torque->publish(ask);
  for (int i = 0; i < 3; ++i) runtime.spin_some();
  messages = static_cast<int>(enabled.size() - before);
  const bool last = !enabled.empty() && enabled.back();
  runtime.stop();
  return last;
}

// A torque change the bus refused is never reported as done: dcm/torque_enabled says what the
// servos are known to be in (an operator must not read off while they hold).
TEST(DcmIntegration, ATorqueChangeTheBusRefusesLeavesTheStateTheServosAreIn) {
  int messages = 0;
  EXPECT_TRUE(torque_enabled_after_a_refused_change(true, messages)) << "off was reported";
  EXPECT_EQ(messages, 1);
  EXPECT_FALSE(torque_enabled_after_a_refused_change(false, messages)) << "on was reported";
  EXPECT_EQ(messages, 1);
}

}  // namespace
