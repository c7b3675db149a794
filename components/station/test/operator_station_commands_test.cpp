// mavi::OperatorStation: what the pages command (control, drive and its dead-man, the one driver,
// refusals, estop, time, arm, goal, head), through real WebSockets (operator_station_fixture.hpp).
#include "operator_station_fixture.hpp"

namespace mavi::station {
namespace {

using namespace std::chrono_literals;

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

}  // namespace
}  // namespace mavi::station
