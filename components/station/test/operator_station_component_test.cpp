// mavi::OperatorStation in one process on a simulated clock, with real pages: WebSocket clients
// on 127.0.0.1. The server's thread is real, so the test pumps the runtime until what it waits for
// has come; the dead-man's timing is the simulated clock's, so it is exact.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "mavi/station/binary_frame.hpp"
#include "mavi/station/driver_lease.hpp"
#include "mavi_msgs/msg/ViewCapture.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "ws_test_client.hpp"

namespace mavi::station {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::WsClient;

const std::string kToken = "feedfacefeedfacefeedfacefeedface";

class OperatorStationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mavi_station_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "index.html") << "<!doctype html>";
    clock_ = std::make_shared<SimClock>(Time(std::chrono::seconds(1000)));
    runtime_ = mavi::testing::in_process_runtime(clock_);
    mavi::testing::add_component(
        *runtime_, "mavi::OperatorStation", "station",
        {{"port", std::int64_t{0}}, {"token", kToken}, {"web_root", dir_.string()}});
    ComponentContext& test = runtime_->create_context("test");
    drive_sub_ = test.create_subscription<geometry_msgs::msg::Twist>(
        "cmd_vel/teleop", Qos::reliable(100),
        [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) { drives_.push_back(*m); });
    arm_sub_ = test.create_subscription<geometry_msgs::msg::TwistStamped>(
        "arm/twist", Qos::reliable(100),
        [this](std::shared_ptr<const geometry_msgs::msg::TwistStamped> m) { arm_.push_back(*m); });
    pose_sub_ = test.create_subscription<geometry_msgs::msg::PoseStamped>(
        "arm/pose_goal", Qos::reliable(10),
        [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) { poses_.push_back(*m); });
    estop_sub_ = test.create_subscription<std_msgs::msg::Bool>(
        "estop", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::Bool> m) { estops_.push_back(m->data()); });
    left_ =
        test.create_publisher<sensor_msgs::msg::Image>("stereo/left/image_raw", Qos::sensor_data());
    view_ = test.create_publisher<sensor_msgs::msg::Image>("headset/left/image_raw",
                                                           Qos::sensor_data());
    capture_ = test.create_publisher<mavi_msgs::msg::ViewCapture>("headset/view_capture",
                                                                  Qos::reliable(10));
    runtime_->start(false);
    port_ = static_cast<std::uint16_t>(std::stod(value("port")));
  }
  void TearDown() override {
    runtime_.reset();
    std::filesystem::remove_all(dir_);
  }

  std::string value(const std::string& key) const {
    const auto r = mavi::testing::context_of(*runtime_, "station").diagnostics().report();
    const auto it = r.values.find(key);
    return it == r.values.end() ? "" : it->second;
  }

  // Runs the runtime (on the simulated clock, not moving it) until `done`, for at most 3 s of
  // wall time: the server's thread posts what the pages send.
  template <class Done>
  bool pump(Done done) {
    const auto until = std::chrono::steady_clock::now() + 3s;
    while (std::chrono::steady_clock::now() < until) {
      runtime_->spin_some();
      if (done()) return true;
      std::this_thread::sleep_for(1ms);
    }
    return false;
  }
  // Lets whatever is in flight arrive (wall time), without moving the simulated clock.
  void settle() {
    const auto until = std::chrono::steady_clock::now() + 100ms;
    while (std::chrono::steady_clock::now() < until) {
      runtime_->spin_some();
      std::this_thread::sleep_for(1ms);
    }
  }

  // A page: connected, welcomed; its client id.
  ClientId open(WsClient& page) {
    EXPECT_EQ(page.connect(port_, "/ws?token=" + kToken), 101);
    std::optional<std::string> welcome;
    EXPECT_TRUE(pump([&] { return (welcome = page.read_type("welcome", 20ms)).has_value(); }));
    return welcome ? json::parse(*welcome).at("client").get<ClientId>() : -1;
  }
  // What the page gets next of `type`, while the runtime runs.
  std::optional<json> next(WsClient& page, const std::string& type) {
    std::optional<std::string> m;
    pump([&] { return (m = page.read_type(type, 20ms)).has_value(); });
    if (!m) return std::nullopt;
    return json::parse(*m);
  }
  void take(WsClient& page) {
    page.send_text(R"({"type":"control","action":"take"})");
    ASSERT_TRUE(next(page, "control"));
  }

  std::filesystem::path dir_;
  std::shared_ptr<SimClock> clock_;
  std::unique_ptr<Runtime> runtime_;
  std::uint16_t port_ = 0;
  std::vector<geometry_msgs::msg::Twist> drives_;
  std::vector<geometry_msgs::msg::TwistStamped> arm_;
  std::vector<geometry_msgs::msg::PoseStamped> poses_;
  std::vector<bool> estops_;
  std::shared_ptr<Subscription<geometry_msgs::msg::Twist>> drive_sub_;
  std::shared_ptr<Subscription<geometry_msgs::msg::TwistStamped>> arm_sub_;
  std::shared_ptr<Subscription<geometry_msgs::msg::PoseStamped>> pose_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> estop_sub_;
  std::shared_ptr<Publisher<sensor_msgs::msg::Image>> left_, view_;
  std::shared_ptr<Publisher<mavi_msgs::msg::ViewCapture>> capture_;
};

TEST_F(OperatorStationTest, CreatesWhatItDeclares) {
  EXPECT_EQ(mavi::testing::endpoint_mismatches_of(*runtime_, "station"), "");
}

TEST_F(OperatorStationTest, DriveReachesCmdVelTeleop) {
  WsClient page;
  open(page);
  take(page);
  page.send_text(R"({"type":"drive","vx":0.3,"vy":-0.1,"wz":0.5})");
  ASSERT_TRUE(pump([&] { return drives_.size() == 1; }));
  EXPECT_EQ(drives_[0].linear().x(), 0.3);
  EXPECT_EQ(drives_[0].linear().y(), -0.1);
  EXPECT_EQ(drives_[0].angular().z(), 0.5);
}

TEST_F(OperatorStationTest, SilenceFor250msPublishesOneZeroThenNothing) {
  WsClient page;
  open(page);
  take(page);
  page.send_text(R"({"type":"drive","vx":0.3,"vy":0,"wz":0})");
  page.send_text(R"({"type":"arm_twist","vx":0.05,"vy":0,"vz":0,"wx":0,"wy":0,"wz":0})");
  ASSERT_TRUE(pump([&] { return drives_.size() == 1 && arm_.size() == 1; }));
  mavi::testing::run_for(*runtime_, *clock_, 230ms);
  EXPECT_EQ(drives_.size(), 1u) << "not yet";
  mavi::testing::run_for(*runtime_, *clock_, 50ms);
  ASSERT_EQ(drives_.size(), 2u);
  EXPECT_EQ(drives_[1].linear().x(), 0.0);
  ASSERT_EQ(arm_.size(), 2u);
  EXPECT_EQ(arm_[1].twist().linear().x(), 0.0);
  EXPECT_EQ(arm_[1].header().frame_id(), "base_link");
  mavi::testing::run_for(*runtime_, *clock_, 2s);
  EXPECT_EQ(drives_.size(), 2u) << "one zero, then nothing";
  EXPECT_EQ(arm_.size(), 2u);
}

TEST_F(OperatorStationTest, TheDriversSocketClosingPublishesAZero) {
  WsClient page;
  open(page);
  take(page);
  page.send_text(R"({"type":"drive","vx":0.3,"vy":0,"wz":0})");
  ASSERT_TRUE(pump([&] { return drives_.size() == 1; }));
  page.drop();  // the tab killed: no closing handshake
  ASSERT_TRUE(pump([&] { return drives_.size() == 2; })) << "no zero at the close";
  EXPECT_EQ(drives_[1].linear().x(), 0.0);
  mavi::testing::run_for(*runtime_, *clock_, 1s);
  EXPECT_EQ(drives_.size(), 2u) << "and the dead-man adds none";
}

TEST_F(OperatorStationTest, ASecondPageCannotDriveUntilHandedOver) {
  WsClient a, b;
  const ClientId ida = open(a);
  const ClientId idb = open(b);
  take(a);
  b.send_text(R"({"type":"control","action":"take"})");
  auto refused = next(b, "error");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->at("for"), "control");
  b.send_text(R"({"type":"drive","vx":0.3,"vy":0,"wz":0})");
  refused = next(b, "error");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->at("for"), "drive");
  EXPECT_NE(
      refused->at("reason").get<std::string>().find("client " + std::to_string(ida) + " drives"),
      std::string::npos)
      << *refused;
  settle();
  EXPECT_TRUE(drives_.empty());
  a.send_text(R"({"type":"control","action":"hand_over","to":)" + std::to_string(idb) + "}");
  std::optional<json> state;
  ASSERT_TRUE(pump([&] {
    state = next(b, "control");
    return state && state->at("driver") == idb;
  }));
  EXPECT_EQ(state->at("you"), idb);
  EXPECT_EQ(state->at("clients"), json::array({ida, idb}));
  b.send_text(R"({"type":"drive","vx":0.2,"vy":0,"wz":0})");
  ASSERT_TRUE(pump([&] { return drives_.size() == 1; }));
  EXPECT_EQ(drives_[0].linear().x(), 0.2);
  a.send_text(R"({"type":"drive","vx":0.3,"vy":0,"wz":0})");
  ASSERT_TRUE(next(a, "error"));
  settle();
  EXPECT_EQ(drives_.size(), 1u);
}

TEST_F(OperatorStationTest, BadMessagesAreRefusedCountedAndMoveNothing) {
  WsClient page;
  open(page);
  take(page);
  const std::vector<std::string> bad = {
      "not json",
      R"({"type":"teleport"})",
      R"({"type":"drive","vx":"NaN","vy":0,"wz":0})",
      R"({"type":"drive","vx":9,"vy":0,"wz":0})",
      R"({"type":"drive","vx":0.1,"vy":0})",
      R"({"type":"drive","vx":0.1,"vy":0,"wz":0,"extra":1})",
      std::string(70000, ' '),
  };
  for (const std::string& m : bad) {
    page.send_text(m);
    const auto e = next(page, "error");
    ASSERT_TRUE(e) << m.substr(0, 60);
    EXPECT_FALSE(e->at("reason").get<std::string>().empty());
  }
  page.send_binary("\x01");
  ASSERT_TRUE(next(page, "error"));
  ASSERT_TRUE(pump([&] { return value("rejected_messages") == "8"; }))
      << value("rejected_messages");
  settle();
  EXPECT_TRUE(drives_.empty());
  page.send_text(R"({"type":"drive","vx":0.1,"vy":0,"wz":0})");  // the connection is still up
  ASSERT_TRUE(pump([&] { return drives_.size() == 1; }));
  mavi::testing::run_for(*runtime_, *clock_, 1s);  // the state panel's second
  const auto diagnostics = next(page, "diagnostics");
  ASSERT_TRUE(diagnostics);
  EXPECT_EQ(diagnostics->at("station").at("rejected_messages"), 8);
  EXPECT_EQ(diagnostics->at("station").at("clients"), 1);
}

TEST_F(OperatorStationTest, AWatchedPictureReachesThePageAsAVideoFrame) {
  WsClient page;
  open(page);
  page.send_text(R"({"type":"video","streams":["stereo/left","headset/left"]})");
  ASSERT_TRUE(pump([&] { return left_->subscriber_count() > 0 && view_->subscriber_count() > 0; }));
  auto image = std::make_unique<sensor_msgs::msg::Image>();
  stamp(image->header(), Time(std::chrono::milliseconds(999'950)), "stereo_left_optical");
  image->width(64);
  image->height(48);
  image->encoding("rgb8");
  image->step(64 * 3);
  image->data().resize(64 * 48 * 3);
  for (std::size_t i = 0; i < image->data().size(); ++i)
    image->data()[i] = static_cast<std::uint8_t>(i * 7);
  auto view = std::make_unique<sensor_msgs::msg::Image>(*image);
  left_->publish(std::move(image));
  std::optional<testing::WsMessage> frame;
  ASSERT_TRUE(pump([&] { return (frame = page.read(20ms)) && frame->binary; }));
  const std::vector<std::uint8_t> bytes(frame->data.begin(), frame->data.end());
  auto d = decode_frame(bytes);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->kind, 1);
  json meta = json::parse(d->meta);
  EXPECT_EQ(meta.at("stream"), "stereo/left");
  EXPECT_DOUBLE_EQ(meta.at("stamp").get<double>(), 999.95);
  EXPECT_EQ(meta.at("seq"), 1);
  EXPECT_EQ(meta.at("width"), 64);
  EXPECT_EQ(meta.at("height"), 48);
  ASSERT_GE(d->payload.size(), 4u);
  EXPECT_EQ(d->payload[0], 0xff);  // a JPEG's start of image
  EXPECT_EQ(d->payload[1], 0xd8);
  // A headset view: stamped when shown; its capture stamp comes from headset/view_capture.
  auto capture = std::make_unique<mavi_msgs::msg::ViewCapture>();
  stamp(capture->header(), Time(std::chrono::milliseconds(1'000'010)), "base_link");
  write_time(capture->capture_stamp(), Time(std::chrono::milliseconds(999'940)));
  capture_->publish(std::move(capture));
  stamp(view->header(), Time(std::chrono::milliseconds(1'000'010)), "headset_left");
  view_->publish(std::move(view));
  ASSERT_TRUE(pump([&] { return (frame = page.read(20ms)) && frame->binary; }));
  const std::vector<std::uint8_t> view_bytes(frame->data.begin(), frame->data.end());
  d = decode_frame(view_bytes);
  ASSERT_TRUE(d);
  meta = json::parse(d->meta);
  EXPECT_EQ(meta.at("stream"), "headset/left");
  EXPECT_DOUBLE_EQ(meta.at("stamp").get<double>(), 999.94);
}

TEST_F(OperatorStationTest, AnyPageMayEngageTheEstopButOnlyTheDriverReleasesIt) {
  WsClient driver, watcher;
  open(driver);
  open(watcher);
  take(driver);
  watcher.send_text(R"({"type":"estop","engaged":true})");
  ASSERT_TRUE(pump([&] { return !estops_.empty() && estops_.back(); }));
  const auto shown = next(driver, "estop");
  ASSERT_TRUE(shown);
  watcher.send_text(R"({"type":"estop","engaged":false})");
  ASSERT_TRUE(next(watcher, "error"));
  driver.send_text(R"({"type":"estop","engaged":false})");
  ASSERT_TRUE(pump([&] { return !estops_.back(); }));
}

TEST_F(OperatorStationTest, TimeIsAnsweredWithTheStationsClock) {
  WsClient page;
  open(page);
  page.send_text(R"({"type":"time","t0":12.5})");
  const auto t = next(page, "time");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->at("t0"), 12.5);
  EXPECT_DOUBLE_EQ(t->at("t1").get<double>(), 1000.0);
}

TEST_F(OperatorStationTest, ANamedPoseIsSentAsAPoseGoal) {
  WsClient page;
  open(page);
  take(page);
  page.send_text(R"({"type":"arm_named","name":"ready"})");
  ASSERT_TRUE(pump([&] { return poses_.size() == 1; }));
  EXPECT_EQ(poses_[0].header().frame_id(), "base_link");
  EXPECT_DOUBLE_EQ(poses_[0].pose().position().x(), 0.55);
  EXPECT_DOUBLE_EQ(poses_[0].pose().position().z(), 0.55);
  EXPECT_DOUBLE_EQ(poses_[0].pose().orientation().w(), 1.0);
}

}  // namespace
}  // namespace mavi::station
