// mavi::Simulator built as the bringup builds it, on a simulated clock: the endpoints it creates
// are exactly the ports describe() declares, in each of its shapes (the whole world; no arm and
// no cameras; the bus alone), and the rendered pair arrives on the StereoPublisher's topics under
// the simulator's prefix, `stereo`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <thread>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "sensor_msgs/msg/Image.hpp"

namespace mavi::sim {
namespace {

using namespace std::chrono_literals;

class SimulatorComponentTest : public ::testing::Test {
 protected:
  void build(std::map<std::string, ParameterValue> values) {
    runtime = mavi::testing::in_process_runtime(clock);
    const std::string pid = std::to_string(getpid());
    // Small cameras and no periodic output: these tests are about the endpoints.
    for (auto& [key, value] : std::map<std::string, ParameterValue>{
             {"link", "/tmp/mavi_sim_component_" + pid},
             {"lidar_link", "/tmp/mavi_sim_component_lidar_" + pid},
             {"camera_width", 32},
             {"camera_height", 24},
             {"status_period_s", 0.0},
             {"step_with_clock", true},
             {"line_timing", false}}) {
      values.emplace(key, value);
    }
    mavi::testing::add_component(*runtime, "mavi::Simulator", "sim", values);
  }
  void TearDown() override {
    if (runtime) runtime->stop();
  }
  const ComponentContext& sim() const { return mavi::testing::context_of(*runtime, "sim"); }
  std::string mismatches() const { return mavi::testing::endpoint_mismatches_of(*runtime, "sim"); }
  std::vector<std::string> topics() const {
    std::vector<std::string> out;
    for (const Endpoint& e : sim().endpoints()) out.push_back(e.topic);
    return out;
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(10)));
  std::unique_ptr<Runtime> runtime;
};

TEST_F(SimulatorComponentTest, TheWholeWorldCreatesExactlyTheTopicsItDescribes) {
  build({});
  EXPECT_EQ(mismatches(), "");
  EXPECT_EQ(topics(),
            (std::vector<std::string>{
                "sim/ground_truth", "sim/arm_joints", "sim/tool_push", "stereo/left/image_raw",
                "stereo/right/image_raw", "stereo/left/camera_info", "stereo/right/camera_info",
                "stereo/left/image_raw/compressed", "stereo/right/image_raw/compressed",
                "stereo/capture_orientation", "sim/obstacle", "sim/snapshot"}));
}

TEST_F(SimulatorComponentTest, WithoutArmAndCamerasTheirTopicsAreNotCreated) {
  build({{"arm_file", std::string()}, {"camera_rate_hz", 0.0}});
  EXPECT_EQ(mismatches(), "");
  EXPECT_EQ(topics(),
            (std::vector<std::string>{"sim/ground_truth", "sim/obstacle", "sim/snapshot"}));
}

TEST_F(SimulatorComponentTest, TheBusAloneHasNoTopics) {
  build({{"world", std::string()}});
  EXPECT_EQ(mismatches(), "");
  EXPECT_TRUE(sim().endpoints().empty());
}

TEST_F(SimulatorComponentTest, PublishesTheRenderedPairUnderTheStereoPrefix) {
  build({{"lidar_link", std::string()}});
  auto& probe = runtime->create_context("probe");
  std::optional<sensor_msgs::msg::Image> left;
  std::optional<geometry_msgs::msg::QuaternionStamped> head;
  auto a = probe.create_subscription<sensor_msgs::msg::Image>(
      "stereo/left/image_raw", Qos::sensor_data(),
      [&](std::shared_ptr<const sensor_msgs::msg::Image> m) { left = *m; });
  auto b = probe.create_subscription<geometry_msgs::msg::QuaternionStamped>(
      "stereo/capture_orientation", Qos::sensor_data(),
      [&](std::shared_ptr<const geometry_msgs::msg::QuaternionStamped> m) { head = *m; });
  runtime->start(false);
  // The cameras render on a thread of their own: step the clock until their pair has come.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!left && std::chrono::steady_clock::now() < deadline) {
    clock->advance(10ms);
    runtime->spin_some();
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(left.has_value());
  EXPECT_EQ(left->width(), 32u);
  EXPECT_EQ(left->height(), 24u);
  EXPECT_EQ(left->header().frame_id(), "stereo_left_optical");
  ASSERT_TRUE(head.has_value());  // published before the pair
  EXPECT_EQ(head->header().frame_id(), "base_link");
}

}  // namespace
}  // namespace mavi::sim
