// The tf tree of the running simulated robot is complete: every frame id that any message
// published in the process names (header.frame_id, child_frame_id, those inside tf and paths)
// resolves to base_link through the transforms seen on tf and tf_static, and no frame gets two
// parents.
//
// What runs is params/sim.yaml itself, `make run`'s launch: every process of it in one runtime
// (the robot's, and the client's with the headset view), in real time for 10 s: the simulator, the
// DCM over the pty, the lidar, the robot state publisher, locomotion, the manipulator, the PTRU,
// the mapping, the navigator, the cameras through the simulator. What is seen is every message
// published, through the runtime's publish observer, so neither the frames nor the topics are a
// list kept here. The launch's parameters are kept but where a test must differ (sim_launch.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "sim_launch.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

class TfTreeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mavi_tf_tree_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
};

TEST_F(TfTreeTest, EveryFrameTheSimulatedRobotNamesResolvesToBaseLink) {
  const bringup::LaunchSpec launch =
      bringup::load_launch_file(find_params_file("sim.yaml", "launch"));
  RuntimeOptions options;
  options.enable_dds = false;  // the client's process too: one runtime, nothing on the network
  options.diagnostics_period = Duration(0);
  options.clock = make_clock(launch.clock);
  options.qos_overrides = launch.qos;
  Runtime runtime(options);

  std::mutex mutex;
  std::map<std::string, std::set<std::string>> named;  // frame -> the topics naming it
  std::set<std::string> without_frame;                 // topics with an empty frame id
  robot::TransformTree tree;
  std::set<std::string> conflicts;
  std::size_t rejected = 0;
  runtime.observe_publications([&](const TopicChannel& channel, const ErasedMessage& message) {
    const std::vector<std::string> ids = channel.frame_ids(message);
    std::lock_guard<std::mutex> lock(mutex);
    for (const std::string& id : ids) {
      if (id.empty())
        without_frame.insert(channel.topic());
      else
        named[id].insert(channel.topic());
    }
    if ((channel.topic() == "tf" || channel.topic() == "tf_static") &&
        channel.type_name() == std::string("tf2_msgs/msg/TFMessage")) {
      const auto& tf = *std::static_pointer_cast<const tf2_msgs::msg::TFMessage>(message);
      for (const auto& t : tf.transforms()) {
        const auto parent = tree.parent_of(t.child_frame_id());
        if (parent && *parent != t.header().frame_id())
          conflicts.insert(t.child_frame_id() + ": from " + *parent + " and from " +
                           t.header().frame_id() + " (on " + channel.topic() + ")");
      }
      rejected += robot::add_transforms(tree, tf);
    }
  });

  const std::vector<std::string> components =
      mavi::testing::add_sim_launch(runtime, launch, dir_, "tf_tree_test");
  // A viewer on both eyes, as the HMD is: the headset view shows (and puts on tf) only the views
  // somebody subscribes, and the launch itself attaches none.
  ComponentContext& viewer = runtime.create_context("tf_tree_test_viewer");
  const auto ignore = [](std::shared_ptr<const sensor_msgs::msg::Image>) {};
  const auto left_view = viewer.create_subscription<sensor_msgs::msg::Image>(
      "headset/left/image_raw", Qos::sensor_data(), ignore);
  const auto right_view = viewer.create_subscription<sensor_msgs::msg::Image>(
      "headset/right/image_raw", Qos::sensor_data(), ignore);
  // Not the list of what is checked (that is whatever was published), but proof that the robot
  // really ran: its sensors, cameras, views and localization all named their frames. It runs 10 s,
  // and on a loaded machine up to 30 s, until each of them has been named.
  const std::vector<std::string> expected{"base_link",
                                          "odom",
                                          "map",
                                          "laser",
                                          "body_imu_link",
                                          "head_imu_link",
                                          "ultrasonic_0",
                                          "ultrasonic_11",
                                          "stereo_left_optical",
                                          "stereo_right_optical",
                                          "headset_left",
                                          "headset_right"};
  const auto all_named = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& f : expected)
      if (!named.count(f)) return false;
    return true;
  };
  runtime.start();
  std::this_thread::sleep_for(10s);
  for (int waited = 0; waited < 200 && !all_named(); ++waited) std::this_thread::sleep_for(100ms);
  runtime.stop();

  std::lock_guard<std::mutex> lock(mutex);
  std::ostringstream seen, unresolved;
  for (const auto& [frame, topics] : named) {
    std::string on;
    for (const auto& t : topics) on += (on.empty() ? "" : ", ") + t;
    seen << "  " << frame << " (" << on << ")\n";
    if (!tree.lookup("base_link", frame)) unresolved << "  " << frame << " (" << on << ")\n";
  }
  std::string empty;
  for (const auto& t : without_frame) empty += (empty.empty() ? "" : ", ") + t;
  std::printf("%zu components ran; frames named:\n%sno frame (empty id) on: %s\n",
              components.size(), seen.str().c_str(), empty.c_str());
  EXPECT_TRUE(unresolved.str().empty())
      << "frames named but not connected to base_link by tf/tf_static:\n"
      << unresolved.str();
  std::string twice;
  for (const auto& c : conflicts) twice += "  " + c + "\n";
  EXPECT_TRUE(conflicts.empty()) << "frames with two parents:\n" << twice;
  EXPECT_EQ(rejected, 0u) << "transforms refused (empty names, non-finite, a loop)";
  for (const std::string& frame : expected)
    EXPECT_TRUE(named.count(frame)) << frame << " was never named: did that part run?";
}

}  // namespace
