// mavi::OperatorStation: what the pages are shown (video frames, the map, the downlink latency from
// painted frames, proximity, haptics, the scan, the distance left), through real WebSockets
// (operator_station_fixture.hpp).
#include "operator_station_fixture.hpp"

namespace mavi::station {
namespace {

using namespace std::chrono_literals;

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
