// mavi::HeadsetView on a simulated clock: each view pair goes out with its frames on tf,
// base_link -> headset_{left,right}, the cameras' optical frames with the head at the display
// orientation (the robot description at its PTRU angles), which is the capture camera turned by
// the re-projection's rotation; and only the eyes someone watches are re-projected.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <filesystem>
#include <map>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/reprojection.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "mavi_msgs/msg/ViewCapture.hpp"
#include "sensor_msgs/msg/CameraInfo.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "std_msgs/msg/Float64.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::ptru {
namespace {

using namespace std::chrono_literals;

const robot::RobotDescription& urdf() {
  static const robot::RobotDescription d = robot::RobotDescription::load(MAVI_ROBOT_URDF);
  return d;
}

Eigen::Isometry3d head_at(const std::string& frame, const Eigen::Quaterniond& orientation) {
  const PtruAngles a = angles_of(orientation);
  const std::map<std::string, double> q{
      {"ptru_pan", a.pan}, {"ptru_tilt", a.tilt}, {"ptru_roll", a.roll}};
  return urdf().transform(frame, [&](const std::string& joint) { return q.at(joint); });
}

Eigen::Isometry3d pose_of(const geometry_msgs::msg::TransformStamped& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  const auto& r = t.transform().rotation();
  p.linear() = Eigen::Quaterniond(r.w(), r.x(), r.y(), r.z()).toRotationMatrix();
  const auto& v = t.transform().translation();
  p.translation() = Eigen::Vector3d(v.x(), v.y(), v.z());
  return p;
}

class HeadsetViewTest : public ::testing::Test {
 protected:
  void SetUp() override { build(/*watch_left=*/true); }
  // The component and the test's endpoints; `watch_left`: the left view is subscribed (`views`).
  void build(bool watch_left) {
    runtime = mavi::testing::in_process_runtime(clock);
    mavi::testing::add_component(*runtime, "mavi::HeadsetView", "headset",
                                 {{"view_width", std::int64_t{16}},
                                  {"view_height", std::int64_t{16}},
                                  {"predictor", std::string("hold")},
                                  {"urdf_file", std::string(MAVI_ROBOT_URDF)}});
    ctx = &runtime->create_context("test");
    info = ctx->create_publisher<sensor_msgs::msg::CameraInfo>("stereo/left/camera_info",
                                                               Qos::sensor_data());
    left =
        ctx->create_publisher<sensor_msgs::msg::Image>("stereo/left/image_raw", Qos::sensor_data());
    right = ctx->create_publisher<sensor_msgs::msg::Image>("stereo/right/image_raw",
                                                           Qos::sensor_data());
    capture = ctx->create_publisher<geometry_msgs::msg::QuaternionStamped>(
        "stereo/capture_orientation", Qos::sensor_data());
    hmd = ctx->create_publisher<geometry_msgs::msg::QuaternionStamped>("hmd/orientation",
                                                                       Qos::sensor_data());
    tf_sub = ctx->create_subscription<tf2_msgs::msg::TFMessage>(
        "tf", Qos::reliable(100),
        [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) { frames.push_back(*m); });
    if (watch_left) view_sub = watch("headset/left/image_raw", views);
    runtime->start(false);
  }
  // Subscribes a view topic: from now on somebody watches that eye.
  std::shared_ptr<Subscription<sensor_msgs::msg::Image>> watch(
      const std::string& topic, std::vector<sensor_msgs::msg::Image>& into) {
    return ctx->create_subscription<sensor_msgs::msg::Image>(
        topic, Qos::sensor_data(),
        [&into](std::shared_ptr<const sensor_msgs::msg::Image> m) { into.push_back(*m); });
  }
  std::uint64_t published_on(const std::string& topic) const {
    for (const TopicStats& s : runtime->topic_stats())
      if (s.topic == topic) return s.published;
    return 0;
  }
  void TearDown() override { runtime->stop(); }

  void publish_quaternion(Publisher<geometry_msgs::msg::QuaternionStamped>& p,
                          const Eigen::Quaterniond& q) {
    geometry_msgs::msg::QuaternionStamped m;
    stamp(m.header(), clock->now(), "base_link");
    m.quaternion().w(q.w());
    m.quaternion().x(q.x());
    m.quaternion().y(q.y());
    m.quaternion().z(q.z());
    p.publish(m);
  }
  // A capture with the head at `c`: its orientation, the lens, and both pictures.
  void publish_pair(const Eigen::Quaterniond& c,
                    const std::string& left_frame = "stereo_left_optical") {
    publish_quaternion(*capture, c);
    sensor_msgs::msg::CameraInfo k;
    k.width(32);
    k.height(24);
    k.k({20, 0, 15.5, 0, 20, 11.5, 0, 0, 1});
    k.distortion_model("plumb_bob");
    info->publish(k);
    for (const bool is_right : {false, true}) {
      sensor_msgs::msg::Image m;
      stamp(m.header(), clock->now(), is_right ? "stereo_right_optical" : left_frame);
      m.width(32);
      m.height(24);
      m.encoding("rgb8");
      m.step(32 * 3);
      m.data(std::vector<std::uint8_t>(32 * 24 * 3, 90));
      (is_right ? right : left)->publish(m);
    }
  }
  void run_for(Duration d) { mavi::testing::run_for(*runtime, *clock, d); }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(50)));
  std::unique_ptr<Runtime> runtime;
  ComponentContext* ctx = nullptr;
  std::shared_ptr<Publisher<sensor_msgs::msg::CameraInfo>> info;
  std::shared_ptr<Publisher<sensor_msgs::msg::Image>> left, right;
  std::shared_ptr<Publisher<geometry_msgs::msg::QuaternionStamped>> capture, hmd;
  std::shared_ptr<Subscription<tf2_msgs::msg::TFMessage>> tf_sub;
  std::shared_ptr<Subscription<sensor_msgs::msg::Image>> view_sub;
  std::vector<tf2_msgs::msg::TFMessage> frames;
  std::vector<sensor_msgs::msg::Image> views;
};

TEST_F(HeadsetViewTest, EachViewGoesOutWithItsFramesTheCamerasWithTheHeadAtTheDisplay) {
  const Eigen::Quaterniond c = orientation_of({0.3, 0.1, -0.05});
  const Eigen::Quaterniond d =
      orientation_of({0.5, -0.2, 0.1});  // where the head is when the view is shown
  publish_quaternion(*hmd, d);
  publish_pair(c);
  run_for(100ms);
  ASSERT_FALSE(views.empty());
  ASSERT_EQ(frames.size(), views.size()) << "one tf message per view pair";
  const auto& tf = frames.back();
  ASSERT_EQ(tf.transforms().size(), 2u);
  for (const auto& t : tf.transforms()) {
    EXPECT_EQ(t.header().frame_id(), "base_link");
    EXPECT_EQ(t.header().stamp().sec(), views.back().header().stamp().sec());
    EXPECT_EQ(t.header().stamp().nanosec(), views.back().header().stamp().nanosec());
    const bool is_right = t.child_frame_id() == "headset_right";
    EXPECT_TRUE(is_right || t.child_frame_id() == "headset_left") << t.child_frame_id();
    const std::string camera = is_right ? "stereo_right_optical" : "stereo_left_optical";
    const Eigen::Isometry3d view = pose_of(t);
    EXPECT_TRUE(view.isApprox(head_at(camera, d), 1e-9)) << t.child_frame_id();
    // The same as the capture camera turned by the re-projection's rotation.
    const Eigen::Quaterniond r = view_rotation(c, d);
    const Eigen::Matrix3d turned = head_at(camera, c).linear() * r.toRotationMatrix();
    EXPECT_LT(Eigen::AngleAxisd(turned.transpose() * view.linear()).angle(), 1e-9);
  }
  EXPECT_EQ(views.back().header().frame_id(), "headset_left");
}

TEST_F(HeadsetViewTest, APictureInAFrameTheDescriptionLacksGivesItsViewNoFrame) {
  publish_quaternion(*hmd, Eigen::Quaterniond::Identity());
  publish_pair(Eigen::Quaterniond::Identity(), "webcam");
  run_for(100ms);
  ASSERT_FALSE(views.empty()) << "the view is still shown";
  ASSERT_FALSE(frames.empty());
  ASSERT_EQ(frames.back().transforms().size(), 1u);
  EXPECT_EQ(frames.back().transforms()[0].child_frame_id(), "headset_right");
}

TEST_F(HeadsetViewTest, OnlyTheEyesSomeoneWatchesAreReprojected) {
  publish_quaternion(*hmd, Eigen::Quaterniond::Identity());
  publish_pair(Eigen::Quaterniond::Identity());
  run_for(100ms);
  EXPECT_GT(published_on("headset/left/image_raw"), 0u);
  EXPECT_EQ(published_on("headset/right/image_raw"), 0u) << "nobody watches the right eye";
  ASSERT_FALSE(frames.empty()) << "a view shown has its frames";
  EXPECT_EQ(frames.back().transforms().size(), 2u);

  std::vector<sensor_msgs::msg::Image> right_views;
  const auto right_sub = watch("headset/right/image_raw", right_views);
  run_for(100ms);
  EXPECT_FALSE(right_views.empty()) << "a late viewer gets views from then on";
  EXPECT_EQ(right_views.back().header().frame_id(), "headset_right");
}

TEST_F(HeadsetViewTest, ACameraInfoThatIsNoCameraAndANanHeadAreSurvivedNotShown) {
  publish_quaternion(*hmd, Eigen::Quaterniond::Identity());
  publish_pair(Eigen::Quaterniond::Identity());
  run_for(100ms);
  ASSERT_FALSE(views.empty());
  // Intrinsics from the network that no camera has: ignored, the lens known before stays.
  for (const double fx : {std::numeric_limits<double>::infinity(), 20.0}) {
    sensor_msgs::msg::CameraInfo k;
    k.width(fx == 20.0 ? 100000 : 32);
    k.height(24);
    k.k({fx, 0, 15.5, 0, 20, std::numeric_limits<double>::quiet_NaN(), 0, 0, 1});
    info->publish(k);
  }
  const std::size_t before = views.size();
  run_for(100ms);
  EXPECT_GT(views.size(), before) << "the views go on with the lens known before";
  // A head orientation that is no rotation: not taken (the views go on from the last head that
  // was one), and no crash.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  publish_quaternion(*hmd, Eigen::Quaterniond(nan, nan, nan, nan));
  const std::size_t with_nan = views.size();
  run_for(100ms);
  EXPECT_GT(views.size(), with_nan);
  ASSERT_FALSE(frames.empty());
  for (const auto& t : frames.back().transforms()) {
    const auto& r = t.transform().rotation();
    EXPECT_TRUE(std::isfinite(r.w()) && std::isfinite(r.x()) && std::isfinite(r.y()) &&
                std::isfinite(r.z()))
        << t.child_frame_id();
  }
}

TEST_F(HeadsetViewTest, EachViewPairIsPrecededByItsPicturesCaptureStamp) {
  // The order both arrive in, as a viewer (the operator station) sees them.
  std::vector<std::string> order;
  std::vector<mavi_msgs::msg::ViewCapture> captures;
  const auto capture_sub = ctx->create_subscription<mavi_msgs::msg::ViewCapture>(
      "headset/view_capture", Qos::reliable(10),
      [&](std::shared_ptr<const mavi_msgs::msg::ViewCapture> m) {
        captures.push_back(*m);
        order.push_back("capture");
      });
  const auto order_sub = ctx->create_subscription<sensor_msgs::msg::Image>(
      "headset/left/image_raw", Qos::sensor_data(),
      [&](std::shared_ptr<const sensor_msgs::msg::Image>) { order.push_back("view"); });
  publish_quaternion(*hmd, Eigen::Quaterniond::Identity());
  const Time taken = clock->now();
  publish_pair(Eigen::Quaterniond::Identity());
  run_for(100ms);
  ASSERT_FALSE(views.empty());
  ASSERT_EQ(captures.size(), views.size()) << "one per view pair";
  const auto& c = captures.back();
  EXPECT_EQ(c.header().frame_id(), "base_link");
  EXPECT_EQ(c.header().stamp().sec(), views.back().header().stamp().sec());
  EXPECT_EQ(c.header().stamp().nanosec(), views.back().header().stamp().nanosec());
  const auto shown = views.back().header().stamp();
  const std::int64_t ns = to_ns(taken);
  EXPECT_GT(shown.sec() * 1'000'000'000LL + shown.nanosec(), ns) << "views are stamped when shown";
  EXPECT_EQ(c.capture_stamp().sec(), ns / 1'000'000'000);
  EXPECT_EQ(c.capture_stamp().nanosec(), ns % 1'000'000'000);
  for (std::size_t i = 0; i + 1 < order.size(); i += 2) {
    EXPECT_EQ(order[i], "capture") << i;
    EXPECT_EQ(order[i + 1], "view") << i;
  }
}

class HeadsetViewUnwatchedTest : public HeadsetViewTest {
 protected:
  void SetUp() override { build(/*watch_left=*/false); }
};

TEST_F(HeadsetViewUnwatchedTest, WithNobodyWatchingNoViewNorFrameGoesOutButTheDownlinkLatencyDoes) {
  std::vector<double> downlink;
  const auto downlink_sub = ctx->create_subscription<std_msgs::msg::Float64>(
      "headset/downlink_latency", Qos::reliable(5),
      [&downlink](std::shared_ptr<const std_msgs::msg::Float64> m) {
        downlink.push_back(m->data());
      });
  publish_quaternion(*hmd, Eigen::Quaterniond::Identity());
  publish_pair(Eigen::Quaterniond::Identity());
  run_for(1100ms);  // the downlink latency goes out once a second
  EXPECT_EQ(published_on("headset/left/image_raw"), 0u);
  EXPECT_EQ(published_on("headset/right/image_raw"), 0u);
  EXPECT_TRUE(frames.empty()) << "no view, no view frames on tf";
  EXPECT_EQ(downlink.size(), 1u) << "the robot's head prediction needs it regardless";
}

TEST_F(HeadsetViewUnwatchedTest, ASnapshotIsWrittenWithNobodyWatching) {
  const std::string path = ::testing::TempDir() + "headset_view_unwatched_snapshot.png";
  std::filesystem::remove(path);
  const auto snapshot =
      ctx->create_publisher<std_msgs::msg::String>("headset/snapshot", Qos::reliable(5));
  std_msgs::msg::String request;
  request.data(path);
  snapshot->publish(request);
  publish_quaternion(*hmd, Eigen::Quaterniond::Identity());
  publish_pair(Eigen::Quaterniond::Identity());
  run_for(100ms);
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(published_on("headset/left/image_raw"), 1u) << "the one view the snapshot took";
  EXPECT_EQ(published_on("headset/right/image_raw"), 0u);
  std::filesystem::remove(path);
}

// Either way the pictures come (raw or JPEG), it creates the endpoints its description declares, no
// other, and every port without a condition.
TEST(HeadsetView, CreatesExactlyTheEndpointsItsDescriptionDeclares) {
  for (const bool compressed : {false, true}) {
    const auto runtime = mavi::testing::in_process_runtime();
    mavi::testing::add_component(
        *runtime, "mavi::HeadsetView", "headset",
        {{"compressed", compressed}, {"urdf_file", std::string(MAVI_ROBOT_URDF)}});
    EXPECT_EQ(mavi::testing::endpoint_mismatches_of(*runtime, "headset"), "")
        << "compressed " << compressed;
    const std::vector<Endpoint> endpoints =
        mavi::testing::context_of(*runtime, "headset").endpoints();
    std::size_t jpeg = 0;
    for (const Endpoint& e : endpoints) jpeg += e.topic.ends_with("/image_raw/compressed");
    EXPECT_EQ(jpeg, compressed ? 2u : 0u);
  }
}

// Where the operator station publishes the latency measured to the paint, HeadsetView leaves the
// topic to it: one publisher.
TEST(HeadsetView, WithPublishDownlinkLatencyOffItDoesNotPublishIt) {
  const auto runtime = mavi::testing::in_process_runtime();
  mavi::testing::add_component(
      *runtime, "mavi::HeadsetView", "headset",
      {{"publish_downlink_latency", false}, {"urdf_file", std::string(MAVI_ROBOT_URDF)}});
  EXPECT_EQ(mavi::testing::endpoint_mismatches_of(*runtime, "headset"), "");
  for (const Endpoint& e : mavi::testing::context_of(*runtime, "headset").endpoints())
    EXPECT_NE(e.topic, "headset/downlink_latency");
}

}  // namespace
}  // namespace mavi::ptru
