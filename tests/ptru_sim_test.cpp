// The head on the simulated MAVI, in real time: mavi::Simulator, mavi::Dcm over the pty,
// mavi::Ptru and the client's mavi::HeadsetView. A sequence of HMD orientations moves the
// simulated PTRU; the head IMU (read by the DCM over the bus) must agree with them, and the
// headset view must show pictures turned to them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <mutex>
#include <thread>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/PtruState.hpp"
#include "realtime_priorities.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "sensor_msgs/msg/Imu.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/Float64.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;
using namespace mavi::ptru;

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, "test");
}

TEST(PtruSim, HeadCommandsMoveTheSimulatedHeadAndTheHeadImuAgrees) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const std::string link = "/tmp/mavi_ptru_" + std::to_string(getpid());
  runtime.add_component("mavi::Simulator", "sim",
                        resolve("mavi::Simulator", {{"link", link},
                                                    {"camera_rate_hz", 10.0},
                                                    {"camera_width", 160},
                                                    {"camera_height", 120},
                                                    {"camera_model", std::string("fisheye")},
                                                    {"camera_fov", 3.2},
                                                    {"lidar_link", std::string()},
                                                    {"status_period_s", 0.0},
                                                    {"realtime_priority",
                                                     std::int64_t{mavi::testing::kDevicePriority}},
                                                    {"seed", std::int64_t{3}}}));
  runtime.executor("control", ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
  runtime.add_component("mavi::Dcm", "dcm", resolve("mavi::Dcm", {{"port", link}}), "control");
  runtime.add_component("mavi::Ptru", "ptru", resolve("mavi::Ptru", {}), "control");
  runtime.add_component(
      "mavi::HeadsetView", "headset",
      resolve("mavi::HeadsetView", {{"view_width", 64}, {"view_height", 64}, {"rate_hz", 10.0}}));
  ComponentContext& test = runtime.create_context("test");
  std::mutex mutex;
  std::optional<Eigen::Quaterniond> imu;
  std::uint64_t views = 0;
  std::optional<double> downlink;
  std::optional<mavi_msgs::msg::PtruState> state;
  auto imu_sub = test.create_subscription<sensor_msgs::msg::Imu>(
      "imu/head", Qos::sensor_data(), [&](std::shared_ptr<const sensor_msgs::msg::Imu> m) {
        std::lock_guard<std::mutex> lock(mutex);
        imu = Eigen::Quaterniond{m->orientation().w(), m->orientation().x(), m->orientation().y(),
                                 m->orientation().z()};
      });
  auto view_sub = test.create_subscription<sensor_msgs::msg::Image>(
      "headset/left/image_raw", Qos::sensor_data(),
      [&](std::shared_ptr<const sensor_msgs::msg::Image>) {
        std::lock_guard<std::mutex> lock(mutex);
        ++views;
      });
  auto downlink_sub = test.create_subscription<std_msgs::msg::Float64>(
      "headset/downlink_latency", Qos::reliable(5),
      [&](std::shared_ptr<const std_msgs::msg::Float64> m) {
        std::lock_guard<std::mutex> lock(mutex);
        downlink = m->data();
      });
  auto state_sub = test.create_subscription<mavi_msgs::msg::PtruState>(
      "ptru/state", Qos::sensor_data(), [&](std::shared_ptr<const mavi_msgs::msg::PtruState> m) {
        std::lock_guard<std::mutex> lock(mutex);
        state = *m;
      });
  auto hmd = test.create_publisher<geometry_msgs::msg::QuaternionStamped>("hmd/orientation",
                                                                          Qos::sensor_data());
  runtime.start();
  std::this_thread::sleep_for(
      1500ms);  // the DCM's start-up; torque comes on with the first joint goals' dcm/torque
  auto torque = test.create_publisher<std_msgs::msg::Bool>("dcm/torque", Qos::reliable(10));
  {
    auto on = std::make_unique<std_msgs::msg::Bool>();
    on->data(true);
    torque->publish(std::move(on));
  }
  const PtruAngles targets[] = {{0.6, 0.3, 0.1}, {-0.9, -0.4, -0.2}, {0.2, 0.0, 0.3}};
  for (const PtruAngles& a : targets) {
    const Eigen::Quaterniond q = orientation_of(a);
    // Held for 1.5 s at 60 Hz, as an HMD streams it.
    for (int i = 0; i < 90; ++i) {
      auto m = std::make_unique<geometry_msgs::msg::QuaternionStamped>();
      stamp(m->header(), test.now(), "base_link");
      m->quaternion().w(q.w());
      m->quaternion().x(q.x());
      m->quaternion().y(q.y());
      m->quaternion().z(q.z());
      hmd->publish(std::move(m));
      std::this_thread::sleep_for(16ms);
    }
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_TRUE(imu);
    ASSERT_TRUE(state);
    // The body faces east (yaw 0) at the start, so the head IMU's orientation is the head's in
    // base_link, up to the BNO055's slowly wandering heading.
    const double imu_error = imu->angularDistance(q) * 180 / M_PI;
    std::printf(
        "head (%.2f, %.2f, %.2f) rad: the head IMU is %.2f deg from the request, ptru/state %.2f "
        "deg\n",
        a.pan, a.tilt, a.roll, imu_error, state->view_error() * 180 / M_PI);
    EXPECT_LT(imu_error, 2.0);
    EXPECT_NEAR(state->pan(), a.pan, 0.01);
    EXPECT_NEAR(state->tilt(), a.tilt, 0.01);
    EXPECT_NEAR(state->roll(), a.roll, 0.01);
  }
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_GT(views, 20u) << "the headset view shows pictures";
  ASSERT_TRUE(downlink);
  EXPECT_GT(*downlink, 0.0);
  EXPECT_LT(*downlink, 0.5);
}

}  // namespace
