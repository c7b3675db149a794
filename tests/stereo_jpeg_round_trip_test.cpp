// The stereo pictures over JPEG, end to end in one process: the StereoPublisher (the camera
// driver's and the simulator's) encodes a pair, mavi::HeadsetView (compressed: true) decodes it
// and shows it. With re-projection off and the view's intrinsics those of the cameras, each view
// is its picture as the codec returns it: the stamps survive (a view is shown only for a pair whose
// stamps match each other and a capture orientation, and the downlink latency is computed from
// them), the sizes are exact, and the pixels are within the codec's bound at its quality.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/codec/jpeg_decoder.hpp"
#include "mavi/codec/jpeg_encoder.hpp"
#include "mavi/codec/testing/test_picture.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "sensor_msgs/msg/CompressedImage.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "std_msgs/msg/Float64.hpp"
#include "stereo_publisher.hpp"

namespace mavi {
namespace {

using namespace std::chrono_literals;
using codec::testing::mean_abs_diff;
using codec::testing::test_picture;

constexpr int kWidth = 640, kHeight = 480;
constexpr double kFocal = 500;  // px
constexpr int kQuality = 90;
// jpeg_test's bound for quality 90, 4:2:0, on test_picture at 640 x 480 (measured 1.31-1.33).
constexpr double kCodecBound = 1.5;
constexpr double kDisplayLatency = 0.016;

class StereoJpegRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    runtime = testing::in_process_runtime(clock);
    testing::add_component(
        *runtime, "mavi::HeadsetView", "headset",
        {{"compressed", true},
         {"reproject", false},
         {"view_width", std::int64_t{kWidth}},
         {"view_height", std::int64_t{kHeight}},
         // The cameras' own: fx = (width / 2) / tan(fov / 2) = kFocal, principal point centred.
         {"view_fov", 2 * std::atan(kWidth / 2.0 / kFocal)},
         {"display_latency_s", kDisplayLatency},
         {"predictor", std::string("hold")},
         {"urdf_file", std::string(MAVI_ROBOT_URDF)}});
    auto& robot = runtime->create_context("robot");
    stereo = std::make_unique<camera::StereoPublisher>(
        robot, "stereo", "stereo", camera::StereoIntrinsics{kFocal, false, 0.06});
    stereo->set_jpeg_quality(kQuality);
    auto& probe = runtime->create_context("probe");
    for (const bool right : {false, true}) {
      subscriptions.push_back(probe.create_subscription<sensor_msgs::msg::Image>(
          right ? "headset/right/image_raw" : "headset/left/image_raw", Qos::sensor_data(),
          [this, right](std::shared_ptr<const sensor_msgs::msg::Image> m) {
            (right ? right_view : left_view) = *m;
            ++views;
          }));
      subscriptions.push_back(probe.create_subscription<sensor_msgs::msg::CompressedImage>(
          right ? "stereo/right/image_raw/compressed" : "stereo/left/image_raw/compressed",
          Qos::sensor_data(),
          [this, right](std::shared_ptr<const sensor_msgs::msg::CompressedImage> m) {
            (right ? right_jpeg : left_jpeg) = *m;
          }));
    }
    subscriptions.push_back(probe.create_subscription<std_msgs::msg::Float64>(
        "headset/downlink_latency", Qos::reliable(5),
        [this](std::shared_ptr<const std_msgs::msg::Float64> m) { downlink = m->data(); }));
    jpeg_out = probe.create_publisher<sensor_msgs::msg::CompressedImage>(
        "stereo/left/image_raw/compressed", Qos::sensor_data());
    runtime->start(false);
  }
  void TearDown() override { runtime->stop(); }

  // A pair captured `age` before now, the head at the identity; delivered at once.
  void publish_pair(const std::vector<std::uint8_t>& left, const std::vector<std::uint8_t>& right,
                    Duration age) {
    stereo->publish({kWidth, kHeight, left}, {kWidth, kHeight, right}, clock->now() - age,
                    {1, 0, 0, 0});
    runtime->spin_some();
  }
  void run_for(Duration d) { testing::run_for(*runtime, *clock, d); }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(100)));
  std::unique_ptr<Runtime> runtime;
  std::unique_ptr<camera::StereoPublisher> stereo;
  std::vector<std::shared_ptr<void>> subscriptions;
  std::shared_ptr<Publisher<sensor_msgs::msg::CompressedImage>> jpeg_out;
  std::optional<sensor_msgs::msg::Image> left_view, right_view;
  std::optional<sensor_msgs::msg::CompressedImage> left_jpeg, right_jpeg;
  std::optional<double> downlink;
  int views = 0;
};

TEST_F(StereoJpegRoundTrip, ThePairArrivesWithItsStampsExactSizesAndWithinTheCodecsBound) {
  const auto left = test_picture(kWidth, kHeight, 21), right = test_picture(kWidth, kHeight, 22);
  const Time captured = clock->now() - 250ms;
  publish_pair(left, right, 250ms);
  run_for(1100ms);  // past the 1 s in which the downlink latency is reported

  // The JPEG messages: the library's bytes exactly, the pair's stamp, its cameras' frames.
  codec::JpegEncoder encoder({.quality = kQuality});
  for (const bool is_right : {false, true}) {
    const auto& m = is_right ? right_jpeg : left_jpeg;
    ASSERT_TRUE(m.has_value());
    std::vector<std::uint8_t> expected;
    ASSERT_TRUE(encoder.encode(is_right ? right : left, kWidth, kHeight, expected));
    EXPECT_EQ(m->data(), expected);
    EXPECT_EQ(m->format(), "rgb8; jpeg compressed bgr8");
    EXPECT_EQ(m->header().frame_id(), is_right ? "stereo_right_optical" : "stereo_left_optical");
    const std::int64_t ns = captured.time_since_epoch().count();
    EXPECT_EQ(m->header().stamp().sec(), ns / 1'000'000'000);
    EXPECT_EQ(m->header().stamp().nanosec(), ns % 1'000'000'000);
  }

  // The views: shown at all only because both pictures' stamps matched the capture orientation's.
  ASSERT_TRUE(left_view.has_value());
  ASSERT_TRUE(right_view.has_value());
  codec::JpegDecoder decoder;
  for (const bool is_right : {false, true}) {
    const auto& view = is_right ? *right_view : *left_view;
    EXPECT_EQ(view.width(), static_cast<std::uint32_t>(kWidth));
    EXPECT_EQ(view.height(), static_cast<std::uint32_t>(kHeight));
    EXPECT_EQ(view.step(), static_cast<std::uint32_t>(kWidth * 3));
    ASSERT_EQ(view.data().size(), std::size_t{kWidth} * kHeight * 3);
    const auto& original = is_right ? right : left;
    const double diff = mean_abs_diff(original, view.data());
    EXPECT_LE(diff, kCodecBound) << (is_right ? "right" : "left");
    // And it is the codec's own result: the view adds nothing (an identity re-projection).
    std::vector<std::uint8_t> decoded;
    ASSERT_TRUE(decoder.decode((is_right ? right_jpeg : left_jpeg)->data(), decoded));
    EXPECT_LE(mean_abs_diff(decoded, view.data()), 0.01) << (is_right ? "right" : "left");
    EXPECT_GT(diff, 0.1) << "it went through JPEG, not the raw topic";
  }
  // The pictures' age on arrival (250 ms, from their stamps) plus the display's own latency.
  ASSERT_TRUE(downlink.has_value());
  EXPECT_NEAR(*downlink, 0.25 + kDisplayLatency, 1e-9);
}

// A JPEG cut short is dropped with a warning, and the pair shown before is shown on, whole: the
// failed decode went into the spare buffer, not into the shown picture.
TEST_F(StereoJpegRoundTrip, ACutShortPictureIsDroppedAndThePreviousPairShowsOnWhole) {
  const auto left = test_picture(kWidth, kHeight, 31), right = test_picture(kWidth, kHeight, 32);
  publish_pair(left, right, 0ms);
  run_for(100ms);
  ASSERT_TRUE(left_view.has_value());
  const std::vector<std::uint8_t> shown = left_view->data();
  ASSERT_TRUE(left_jpeg.has_value());

  // A newer, different picture cut in half: it must not replace the one shown, not even the half
  // of it that decodes.
  sensor_msgs::msg::CompressedImage cut = *left_jpeg;
  stamp(cut.header(), clock->now(), "stereo_left_optical");
  codec::JpegEncoder encoder({.quality = kQuality});
  ASSERT_TRUE(encoder.encode(test_picture(kWidth, kHeight, 33), kWidth, kHeight, cut.data()));
  cut.data().resize(cut.data().size() / 2);
  jpeg_out->publish(cut);
  runtime->spin_some();
  const int before = views;
  left_view.reset();
  run_for(100ms);
  EXPECT_GT(views, before) << "the previous pair is still shown";
  ASSERT_TRUE(left_view.has_value());
  EXPECT_EQ(left_view->data(), shown);
}

}  // namespace
}  // namespace mavi
