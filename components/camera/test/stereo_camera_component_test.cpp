// mavi::StereoCamera on a recording and a simulated clock: the endpoints it creates are exactly
// the ports describe() declares (the StereoPublisher's, <prefix> filled with its `prefix`, and
// joint_states only with capture_orientation), and a grabbed pair arrives on those topics with
// the head's orientation at capture.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <opencv2/videoio.hpp>
#include <optional>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "sensor_msgs/msg/CompressedImage.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "sensor_msgs/msg/JointState.hpp"

namespace mavi::camera {
namespace {

using namespace std::chrono_literals;

class StereoCameraComponentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Three side-by-side 320 x 120 pairs, written with OpenCV's own MJPEG encoder.
    cv::VideoWriter writer(video, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           30, cv::Size(320, 120));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 3; ++i) writer.write(cv::Mat(120, 320, CV_8UC3, cv::Scalar(40, 80, 160)));
  }
  void TearDown() override {
    if (runtime) runtime->stop();
    std::filesystem::remove(video);
  }
  void build(std::map<std::string, ParameterValue> values) {
    runtime = mavi::testing::in_process_runtime(clock);
    values.emplace("left", video);
    mavi::testing::add_component(*runtime, "mavi::StereoCamera", "camera", values);
  }
  const ComponentContext& camera() const { return mavi::testing::context_of(*runtime, "camera"); }
  std::string mismatches() const {
    return mavi::testing::endpoint_mismatches_of(*runtime, "camera");
  }

  const std::string video = (std::filesystem::temp_directory_path() /
                             ("mavi_stereo_component_" + std::to_string(getpid()) + ".avi"))
                                .string();
  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(10)));
  std::unique_ptr<Runtime> runtime;
};

TEST_F(StereoCameraComponentTest, CreatesExactlyTheTopicsItDescribesUnderItsPrefix) {
  build({{"prefix", std::string("cam")}});
  EXPECT_EQ(mismatches(), "");
  std::vector<std::string> topics;
  for (const Endpoint& e : camera().endpoints()) topics.push_back(e.topic);
  EXPECT_EQ(topics,
            (std::vector<std::string>{
                "cam/left/image_raw", "cam/right/image_raw", "cam/left/camera_info",
                "cam/right/camera_info", "cam/left/image_raw/compressed",
                "cam/right/image_raw/compressed", "cam/capture_orientation", "joint_states"}));
}

TEST_F(StereoCameraComponentTest, SubscribesNoJointStatesWithoutCaptureOrientation) {
  build({{"capture_orientation", false}});
  EXPECT_EQ(mismatches(), "");
  for (const Endpoint& e : camera().endpoints()) EXPECT_NE(e.topic, "joint_states");
  EXPECT_EQ(camera().endpoints().size(), 7u);
}

TEST_F(StereoCameraComponentTest, AnEmptyPrefixIsAnErrorNamingIt) {
  try {
    build({{"prefix", std::string()}});
    FAIL() << "an empty prefix was taken";
  } catch (const std::invalid_argument& e) {
    // The parameter's name first, as every parameter error says it, not a topic with a hole.
    EXPECT_EQ(std::string(e.what()).rfind("prefix:", 0), 0u) << e.what();
  }
}

TEST_F(StereoCameraComponentTest, PublishesAGrabbedPairWithTheHeadAtCapture) {
  build({{"prefix", std::string("cam")}, {"frame", std::string("eye")}, {"jpeg_quality", 50}});
  auto& probe = runtime->create_context("probe");
  std::optional<sensor_msgs::msg::Image> left;
  std::optional<sensor_msgs::msg::CompressedImage> right_jpeg;
  std::optional<geometry_msgs::msg::QuaternionStamped> head;
  auto a = probe.create_subscription<sensor_msgs::msg::Image>(
      "cam/left/image_raw", Qos::sensor_data(),
      [&](std::shared_ptr<const sensor_msgs::msg::Image> m) { left = *m; });
  auto b = probe.create_subscription<sensor_msgs::msg::CompressedImage>(
      "cam/right/image_raw/compressed", Qos::sensor_data(),
      [&](std::shared_ptr<const sensor_msgs::msg::CompressedImage> m) { right_jpeg = *m; });
  auto c = probe.create_subscription<geometry_msgs::msg::QuaternionStamped>(
      "cam/capture_orientation", Qos::sensor_data(),
      [&](std::shared_ptr<const geometry_msgs::msg::QuaternionStamped> m) { head = *m; });
  auto joints =
      probe.create_publisher<sensor_msgs::msg::JointState>("joint_states", Qos::sensor_data());
  runtime->start(false);
  sensor_msgs::msg::JointState j;
  stamp(j.header(), clock->now(), "");
  j.name({"ptru_pan", "ptru_tilt", "ptru_roll"});
  j.position({0.3, 0.0, 0.0});
  joints->publish(j);
  runtime->spin_some();
  clock->advance(34ms);  // one period of the 30 Hz grab, within the 50 ms a reading stays fresh
  runtime->spin_some();
  runtime->spin_some();
  ASSERT_TRUE(left.has_value());
  EXPECT_EQ(left->width(), 160u);  // the left half of the side-by-side pair
  EXPECT_EQ(left->header().frame_id(), "eye_left_optical");
  ASSERT_TRUE(right_jpeg.has_value());
  EXPECT_FALSE(right_jpeg->data().empty());
  ASSERT_TRUE(head.has_value());
  EXPECT_EQ(head->header().stamp().sec(), left->header().stamp().sec());
  EXPECT_EQ(head->header().stamp().nanosec(), left->header().stamp().nanosec());
  // A pan alone: 0.3 rad about base_link's z.
  EXPECT_NEAR(std::abs(head->quaternion().w()), std::cos(0.15), 1e-9);
  EXPECT_NEAR(std::abs(head->quaternion().z()), std::sin(0.15), 1e-9);
}

}  // namespace
}  // namespace mavi::camera
