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
#include "geometry_msgs/msg/PoseWithCovarianceStamped.hpp"
#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "geometry_msgs/msg/WrenchStamped.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/runtime/testing/component_harness.hpp"
#include "mavi/station/binary_frame.hpp"
#include "mavi/station/driver_lease.hpp"
#include "mavi_msgs/msg/ViewCapture.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/Float64.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"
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
    test_ = &runtime_->create_context("test");
    ComponentContext& test = *test_;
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
  // The next message of `type` for which `where` holds.
  template <class Where>
  std::optional<json> next_where(WsClient& page, const std::string& type, Where where) {
    const auto until = std::chrono::steady_clock::now() + 3s;
    while (std::chrono::steady_clock::now() < until) {
      auto m = next(page, type);
      if (m && where(*m)) return m;
    }
    return std::nullopt;
  }
  // Every text message the page gets in the next 200 ms (wall time), the runtime running.
  std::vector<json> collect(WsClient& page) {
    std::vector<json> out;
    const auto until = std::chrono::steady_clock::now() + 200ms;
    while (std::chrono::steady_clock::now() < until) {
      runtime_->spin_some();
      if (const auto m = page.read(5ms); m && !m->binary) out.push_back(json::parse(m->data));
    }
    return out;
  }
  // Takes control, and waits for the state that says so: the page may still hold earlier control
  // states (one per page that connected), and a take still in flight could lose to another page's.
  void take(WsClient& page) {
    page.send_text(R"({"type":"control","action":"take"})");
    ASSERT_TRUE(
        next_where(page, "control", [](const json& m) { return m.at("driver") == m.at("you"); }));
  }

  std::filesystem::path dir_;
  std::shared_ptr<SimClock> clock_;
  std::unique_ptr<Runtime> runtime_;
  std::uint16_t port_ = 0;
  ComponentContext* test_ = nullptr;  // the test's own endpoints, also made after the start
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

TEST_F(OperatorStationTest, TheFirstMessageIsTheWelcomeThenTheControlState) {
  WsClient page;
  ASSERT_EQ(page.connect(port_, "/ws?token=" + kToken), 101);
  page.send_text(R"({"type":"time","t0":1})");  // answered on the network thread: still second
  std::optional<testing::WsMessage> first;
  ASSERT_TRUE(pump([&] { return (first = page.read(20ms)).has_value(); }));
  const json welcome = json::parse(first->data);
  EXPECT_EQ(welcome.at("type"), "welcome");
  EXPECT_EQ(welcome.at("client"), 1);
  EXPECT_DOUBLE_EQ(welcome.at("now").get<double>(), 1000.0);
  EXPECT_EQ(welcome.at("streams"),
            json::array({"headset/left", "headset/right", "stereo/left", "stereo/right"}));
  EXPECT_EQ(welcome.at("named_poses").at(0), "ready");
  EXPECT_EQ(welcome.at("limits").at("max_linear_speed"), 0.5);
  EXPECT_EQ(welcome.at("limits").size(), 5u);
  const auto control = next(page, "control");
  ASSERT_TRUE(control);
  EXPECT_TRUE(control->at("driver").is_null());
  EXPECT_EQ(control->at("you"), 1);
  EXPECT_EQ(control->at("clients"), json::array({1}));
  const auto estop = next(page, "estop");
  ASSERT_TRUE(estop);
  EXPECT_EQ(estop->at("engaged"), false);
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

TEST_F(OperatorStationTest, TheMapGoesToEveryPageAsAKind2FrameAlsoOnConnect) {
  WsClient early;
  open(early);
  ComponentContext& test = *test_;
  const auto map = test.create_publisher<nav_msgs::msg::OccupancyGrid>("map", Qos::latched(1));
  auto m = std::make_unique<nav_msgs::msg::OccupancyGrid>();
  stamp(m->header(), clock_->now(), "map");
  m->info().width(3);
  m->info().height(2);
  m->info().resolution(0.05f);
  m->info().origin().position().x(-1.5);
  m->info().origin().position().y(2.0);
  m->info().origin().orientation().w(1);
  m->data({-1, 0, 100, 50, -1, 0});
  map->publish(std::move(m));
  for (WsClient* page : {&early, static_cast<WsClient*>(nullptr)}) {
    WsClient late;
    if (!page) {
      open(late);  // connected after the map: gets it at once
      page = &late;
    }
    std::optional<testing::WsMessage> frame;
    ASSERT_TRUE(pump([&] { return (frame = page->read(20ms)) && frame->binary; }));
    const std::vector<std::uint8_t> bytes(frame->data.begin(), frame->data.end());
    const auto d = decode_frame(bytes);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->kind, 2);
    const json meta = json::parse(d->meta);
    EXPECT_EQ(meta.at("width"), 3);
    EXPECT_EQ(meta.at("height"), 2);
    EXPECT_NEAR(meta.at("resolution").get<double>(), 0.05, 1e-7);
    EXPECT_EQ(meta.at("origin"), json::array({-1.5, 2.0, 0.0}));
    ASSERT_EQ(d->payload.size(), 6u);
    EXPECT_EQ(static_cast<std::int8_t>(d->payload[0]), -1);
    EXPECT_EQ(d->payload[2], 100);
  }
}

TEST_F(OperatorStationTest, GoalCancelAndHeadFromTheDriverAreTheirTopics) {
  ComponentContext& test = *test_;
  std::vector<geometry_msgs::msg::PoseStamped> goals;
  std::vector<bool> cancels;
  std::vector<geometry_msgs::msg::QuaternionStamped> heads;
  const auto goal_sub = test.create_subscription<geometry_msgs::msg::PoseStamped>(
      "goal_pose", Qos::reliable(10),
      [&](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) { goals.push_back(*m); });
  const auto cancel_sub = test.create_subscription<std_msgs::msg::Bool>(
      "navigation/cancel", Qos::reliable(10),
      [&](std::shared_ptr<const std_msgs::msg::Bool> m) { cancels.push_back(m->data()); });
  const auto head_sub = test.create_subscription<geometry_msgs::msg::QuaternionStamped>(
      "hmd/orientation", Qos::sensor_data(),
      [&](std::shared_ptr<const geometry_msgs::msg::QuaternionStamped> m) { heads.push_back(*m); });
  WsClient page;
  open(page);
  take(page);
  page.send_text(R"({"type":"goal","x":4.0,"y":7.25,"yaw":1.5707963267948966})");
  ASSERT_TRUE(pump([&] { return goals.size() == 1; }));
  EXPECT_EQ(goals[0].header().frame_id(), "map");
  EXPECT_EQ(goals[0].pose().position().x(), 4.0);
  EXPECT_NEAR(goals[0].pose().orientation().z(), std::sqrt(0.5), 1e-12);
  // The station's own subscription shows it back (after the empty one of the connect).
  const auto shown = next_where(page, "goal", [](const json& g) { return !g.at("y").is_null(); });
  ASSERT_TRUE(shown);
  EXPECT_EQ(shown->at("y"), 7.25);
  page.send_text(R"({"type":"cancel"})");
  ASSERT_TRUE(pump([&] { return cancels.size() == 1; }));
  EXPECT_TRUE(cancels[0]);
  page.send_text(R"({"type":"head","qw":0.70710678,"qx":0,"qy":0,"qz":0.70710678,"stamp":999.9})");
  ASSERT_TRUE(pump([&] { return heads.size() == 1; }));
  EXPECT_EQ(heads[0].header().frame_id(), "base_link");
  EXPECT_EQ(heads[0].header().stamp().sec(), 999);
  EXPECT_NEAR(heads[0].header().stamp().nanosec(), 900'000'000, 1000);
  EXPECT_NEAR(heads[0].quaternion().w(), std::sqrt(0.5), 1e-12) << "renormalized";
}

TEST_F(OperatorStationTest, TheDriversPaintedFramesGiveTheDownlinkLatency) {
  ComponentContext& test = *test_;
  std::vector<double> latencies;
  const auto sub = test.create_subscription<std_msgs::msg::Float64>(
      "headset/downlink_latency", Qos::reliable(5),
      [&](std::shared_ptr<const std_msgs::msg::Float64> m) { latencies.push_back(m->data()); });
  WsClient driver, watcher;
  open(driver);
  open(watcher);
  take(driver);
  for (const double latency : {0.060, 0.050, 0.070})
    driver.send_text(R"({"type":"painted","stream":"headset/left","stamp":999.5,"paint":)" +
                     std::to_string(999.5 + latency) + "}");
  watcher.send_text(R"({"type":"painted","stream":"headset/left","stamp":999.5,"paint":1002})");
  settle();
  mavi::testing::run_for(*runtime_, *clock_, 1s);
  ASSERT_EQ(latencies.size(), 1u);
  EXPECT_NEAR(latencies[0], 0.060, 1e-6) << "the driver's median; the watcher's not counted";
  mavi::testing::run_for(*runtime_, *clock_, 1s);
  EXPECT_EQ(latencies.size(), 1u) << "no frames painted, nothing published";
}

TEST_F(OperatorStationTest, ProximityHapticsAndTheScanFromTheRobotsState) {
  const auto urdf = robot::RobotDescription::load(MAVI_ROBOT_URDF);
  const double half_length = urdf.footprint().half_length;
  ComponentContext& test = *test_;
  const auto tf_static =
      test.create_publisher<tf2_msgs::msg::TFMessage>("tf_static", Qos::latched(1));
  const auto scan = test.create_publisher<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data());
  const auto pose = test.create_publisher<geometry_msgs::msg::PoseWithCovarianceStamped>(
      "pose", Qos::reliable(10));
  const auto wrench =
      test.create_publisher<geometry_msgs::msg::WrenchStamped>("arm/wrench", Qos::sensor_data());
  const auto state =
      test.create_publisher<std_msgs::msg::String>("collision_monitor/state", Qos::latched(1));
  WsClient page;
  open(page);
  // The laser 0.2 m ahead of base_link, level; one beam straight ahead at 1 m.
  tf2_msgs::msg::TFMessage tf;
  geometry_msgs::msg::TransformStamped t;
  t.header().frame_id("base_link");
  t.child_frame_id("test_laser");
  t.transform().translation().x(0.2);
  t.transform().rotation().w(1);
  tf.transforms().push_back(t);
  tf_static->publish(tf);
  geometry_msgs::msg::PoseWithCovarianceStamped p;
  stamp(p.header(), clock_->now(), "map");
  p.pose().pose().position().x(2.0);
  p.pose().pose().position().y(3.0);
  p.pose().pose().orientation().w(1);
  pose->publish(p);
  sensor_msgs::msg::LaserScan s;
  stamp(s.header(), clock_->now(), "test_laser");
  s.angle_min(0);
  s.angle_increment(0.01f);
  s.range_min(0.15f);
  s.range_max(12);
  s.ranges({1.0f});
  scan->publish(s);
  std_msgs::msg::String slow;
  slow.data("slow: lidar 0.12 m from the footprint");
  state->publish(slow);
  geometry_msgs::msg::WrenchStamped w;
  w.wrench().force().z(-8);  // above contact_force_n (5 N)
  wrench->publish(w);
  settle();
  mavi::testing::run_for(*runtime_, *clock_, 250ms);  // two of the 10 Hz ticks
  std::optional<json> proximity, scan_shown;
  std::set<std::string> cues;
  for (const json& m : collect(page)) {
    const std::string type = m.at("type");
    if (type == "proximity") proximity = m;
    if (type == "scan") scan_shown = m;
    if (type == "haptic") cues.insert(m.at("cue").get<std::string>());
  }
  ASSERT_TRUE(proximity);
  const json& sectors = proximity->at("sectors");
  ASSERT_EQ(sectors.size(), 12u);
  ASSERT_TRUE(sectors[0].is_number()) << *proximity;
  EXPECT_NEAR(sectors[0].get<double>(), 1.2 - half_length, 0.006);
  for (std::size_t i = 1; i < 12; ++i) EXPECT_TRUE(sectors[i].is_null()) << i;
  EXPECT_EQ(proximity->at("state"), "slow: lidar 0.12 m from the footprint");
  ASSERT_TRUE(scan_shown);
  EXPECT_EQ(scan_shown->at("points"), json::array({3.2, 3.0})) << "in map: robot at (2, 3)";
  EXPECT_EQ(cues, (std::set<std::string>{"contact", "slow"}));
}

TEST_F(OperatorStationTest, TheDistanceLeftAlongThePlan) {
  ComponentContext& test = *test_;
  const auto plan = test.create_publisher<nav_msgs::msg::Path>("plan", Qos::latched(1));
  const auto status =
      test.create_publisher<std_msgs::msg::String>("navigation/status", Qos::latched(1));
  const auto pose = test.create_publisher<geometry_msgs::msg::PoseWithCovarianceStamped>(
      "pose", Qos::reliable(10));
  WsClient page;
  open(page);
  nav_msgs::msg::Path path;
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {4.0, 0.0}, {4.0, 3.0}}) {
    geometry_msgs::msg::PoseStamped q;
    q.pose().position().x(x);
    q.pose().position().y(y);
    path.poses().push_back(q);
  }
  plan->publish(path);
  geometry_msgs::msg::PoseWithCovarianceStamped p;
  p.pose().pose().position().x(1.0);
  p.pose().pose().orientation().w(1);
  pose->publish(p);
  const auto shown = next(page, "plan");
  ASSERT_TRUE(shown);
  settle();
  std_msgs::msg::String following;
  following.data("following");
  status->publish(following);
  const auto nav =
      next_where(page, "nav", [](const json& n) { return n.at("status") == "following"; });
  ASSERT_TRUE(nav);
  EXPECT_NEAR(nav->at("distance_left").get<double>(), 6.0, 1e-9);
}

TEST(OperatorStation, BadParametersAreAClearErrorBeforeAnythingListens) {
  const auto build = [](std::map<std::string, ParameterValue> values) {
    const auto runtime = mavi::testing::in_process_runtime();
    values["port"] = std::int64_t{0};
    mavi::testing::add_component(*runtime, "mavi::OperatorStation", "station", values);
  };
  const auto message = [&](std::map<std::string, ParameterValue> values) -> std::string {
    try {
      build(values);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({{"token", std::string("short")}}).find("at least 16"), std::string::npos);
  EXPECT_NE(message({{"token", std::string("with spaces in it, 1234")}}).find("letters, digits"),
            std::string::npos);
  EXPECT_NE(message({{"named_poses", std::string("no_such_file.yaml")}}).find("named_poses"),
            std::string::npos);
  EXPECT_NE(message({{"address", std::string("not-an-address")}}).find("no IP address"),
            std::string::npos);
  EXPECT_EQ(message({}), "") << "its defaults build";
}

}  // namespace
}  // namespace mavi::station
