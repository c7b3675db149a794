#pragma once
// The fixture of mavi::OperatorStation's component tests (operator_station_commands_test.cpp: what
// the pages command; operator_station_feeds_test.cpp: what the pages are shown). The component in
// one process on a simulated clock, with real pages: WebSocket clients on 127.0.0.1. The server's
// thread is real, so the test pumps the runtime until what it waits for has come; the dead-man's
// timing is the simulated clock's, so it is exact.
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

using nlohmann::json;
using testing::WsClient;

inline const std::string kToken = "feedfacefeedfacefeedfacefeedface";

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
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < until) {
      runtime_->spin_some();
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  // Lets whatever is in flight arrive (wall time), without moving the simulated clock.
  void settle() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    while (std::chrono::steady_clock::now() < until) {
      runtime_->spin_some();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  // A page: connected, welcomed; its client id.
  ClientId open(WsClient& page) {
    EXPECT_EQ(page.connect(port_, "/ws?token=" + kToken), 101);
    std::optional<std::string> welcome;
    EXPECT_TRUE(pump([&] {
      return (welcome = page.read_type("welcome", std::chrono::milliseconds(20))).has_value();
    }));
    return welcome ? json::parse(*welcome).at("client").get<ClientId>() : -1;
  }
  // What the page gets next of `type`, while the runtime runs.
  std::optional<json> next(WsClient& page, const std::string& type) {
    std::optional<std::string> m;
    pump([&] { return (m = page.read_type(type, std::chrono::milliseconds(20))).has_value(); });
    if (!m) return std::nullopt;
    return json::parse(*m);
  }
  // The next message of `type` for which `where` holds.
  template <class Where>
  std::optional<json> next_where(WsClient& page, const std::string& type, Where where) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < until) {
      auto m = next(page, type);
      if (m && where(*m)) return m;
    }
    return std::nullopt;
  }
  // Every text message the page gets in the next 200 ms (wall time), the runtime running.
  std::vector<json> collect(WsClient& page) {
    std::vector<json> out;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (std::chrono::steady_clock::now() < until) {
      runtime_->spin_some();
      if (const auto m = page.read(std::chrono::milliseconds(5)); m && !m->binary)
        out.push_back(json::parse(m->data));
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

}  // namespace mavi::station
