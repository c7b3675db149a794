// mavi::Navigator in a runtime on a simulated clock, with the base simulated as a point that
// follows cmd_vel/navigation exactly: a goal across an empty room is planned, followed and
// reached; a box put on the path after the start is seen by the scan, stops the base, and the
// new plan goes round it; bad goals fail with their reason; the footprint is the robot
// description's; the emergency stop cancels the goal and refuses new ones while it is engaged.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/stamp.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::planner {
namespace {

using namespace std::chrono_literals;

struct Box {
  double x0, y0, x1, y1;
};

// Distance along a ray to the nearest box side (slab method), or max_range.
double cast(const std::vector<Box>& boxes, double ox, double oy, double a, double max_range) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = max_range;
  for (const Box& b : boxes) {
    double t0 = 0, t1 = max_range;
    for (int axis = 0; axis < 2; ++axis) {
      const double o = axis == 0 ? ox : oy, d = axis == 0 ? dx : dy, lo = axis == 0 ? b.x0 : b.y0,
                   hi = axis == 0 ? b.x1 : b.y1;
      if (std::abs(d) < 1e-12) {
        if (o < lo || o > hi) t0 = max_range + 1;
        continue;
      }
      double ta = (lo - o) / d, tb = (hi - o) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    if (t0 <= t1 && t0 > 0) best = std::min(best, t0);
  }
  return best;
}

class NavigatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    options.clock = clock;
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::Navigator");
    runtime->add_component("mavi::Navigator", "navigator",
                           Parameters(type.description.parameters, parameters, "test"));
    auto& ctx = runtime->create_context("test");
    map_pub = ctx.create_publisher<nav_msgs::msg::OccupancyGrid>("map", Qos::latched(1));
    goal_pub =
        ctx.create_publisher<geometry_msgs::msg::PoseStamped>("goal_pose", Qos::reliable(10));
    tf_pub = ctx.create_publisher<tf2_msgs::msg::TFMessage>("tf", Qos::reliable(100));
    tf_static_pub = ctx.create_publisher<tf2_msgs::msg::TFMessage>("tf_static", Qos::latched(10));
    scan_pub = ctx.create_publisher<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data());
    cmd_sub = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "cmd_vel/navigation", Qos::reliable(10),
        [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          cmd = *m;
          ++cmds;
        });
    status_sub = ctx.create_subscription<std_msgs::msg::String>(
        "navigation/status", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::String> m) {
          if (statuses.empty() || statuses.back() != m->data()) statuses.push_back(m->data());
        });
    plan_sub = ctx.create_subscription<nav_msgs::msg::Path>(
        "plan", Qos::latched(1), [this](std::shared_ptr<const nav_msgs::msg::Path>) { ++plans; });
    estop = ctx.create_publisher<std_msgs::msg::Bool>(kEmergencyStopTopic, emergency_stop_qos());
    runtime->start(false);
    // A 10 m × 6 m room, walls 0.1 m thick, at 0.05 m.
    walls = {{0, 0, 10, 0.1}, {0, 5.9, 10, 6}, {0, 0, 0.1, 6}, {9.9, 0, 10, 6}};
    publish_room();
    tf2_msgs::msg::TFMessage mount;
    geometry_msgs::msg::TransformStamped laser;
    laser.header().frame_id("base_link");
    laser.child_frame_id("laser");
    laser.transform().rotation().w(1);
    mount.transforms().push_back(laser);
    tf_static_pub->publish(mount);
    publish_tf();
    runtime->spin_some();
  }
  void TearDown() override { runtime->stop(); }

  // The room's map at 0.05 m; cells for which `unknown(x, y)` (their centre, in map) holds are -1.
  void publish_room(const std::function<bool(double, double)>& unknown = {}) {
    nav_msgs::msg::OccupancyGrid m;
    m.header().frame_id("map");
    m.info().resolution(0.05f);
    m.info().width(200);
    m.info().height(120);
    m.info().origin().orientation().w(1);
    std::vector<std::int8_t> cells(200 * 120, 0);
    for (int cy = 0; cy < 120; ++cy)
      for (int cx = 0; cx < 200; ++cx) {
        std::int8_t& c = cells[static_cast<std::size_t>(cy) * 200 + cx];
        if (cx < 2 || cy < 2 || cx >= 198 || cy >= 118)
          c = 100;
        else if (unknown && unknown((cx + 0.5) * 0.05, (cy + 0.5) * 0.05))
          c = -1;
      }
    m.data(cells);
    map_pub->publish(m);
  }
  void publish_tf() {
    tf2_msgs::msg::TFMessage tf;
    geometry_msgs::msg::TransformStamped a, b;
    stamp(a.header(), clock->now(), "map");
    a.child_frame_id("odom");
    a.transform().rotation().w(1);
    stamp(b.header(), clock->now(), "odom");
    b.child_frame_id("base_link");
    b.transform().translation().x(x);
    b.transform().translation().y(y);
    b.transform().rotation().w(std::cos(yaw / 2));
    b.transform().rotation().z(std::sin(yaw / 2));
    tf.transforms().push_back(a);
    tf.transforms().push_back(b);
    tf_pub->publish(tf);
  }
  void publish_scan() {
    sensor_msgs::msg::LaserScan s;
    stamp(s.header(), clock->now(), "laser");
    s.angle_min(static_cast<float>(-M_PI));
    s.angle_increment(static_cast<float>(2 * M_PI / 360));
    s.range_min(0.15f);
    s.range_max(12.0f);
    std::vector<Box> all = walls;
    all.insert(all.end(), obstacles.begin(), obstacles.end());
    std::vector<float> r(360);
    for (int i = 0; i < 360; ++i)
      r[static_cast<std::size_t>(i)] =
          static_cast<float>(cast(all, x, y, yaw - M_PI + i * 2 * M_PI / 360, 12.0));
    s.ranges(r);
    scan_pub->publish(s);
  }
  void send_goal(double gx, double gy, double gyaw, const std::string& frame = "map") {
    geometry_msgs::msg::PoseStamped g;
    g.header().frame_id(frame);
    g.pose().position().x(gx);
    g.pose().position().y(gy);
    g.pose().orientation().w(std::cos(gyaw / 2));
    g.pose().orientation().z(std::sin(gyaw / 2));
    goal_pub->publish(g);
  }
  // Steps the world 10 ms at a time (the base follows the command exactly) until `done` or
  // `seconds` of simulated time. Planning runs on the navigator's thread in real time: while it
  // plans, each step also waits a millisecond of real time for it (the command is zero then).
  template <class Done>
  bool run(double seconds, Done done) {
    for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
      if (done()) return true;
      const bool planning = !statuses.empty() && statuses.back() == "planning";
      if (planning) std::this_thread::sleep_for(1ms);
      clock->advance(10ms);
      const double c = std::cos(yaw), s = std::sin(yaw), dt = 0.01;
      x += (c * cmd.linear().x() - s * cmd.linear().y()) * dt;
      y += (s * cmd.linear().x() + c * cmd.linear().y()) * dt;
      yaw += cmd.angular().z() * dt;
      for (const Box& b : obstacles)
        min_box_gap = std::min(min_box_gap, std::hypot(std::max({b.x0 - x, 0.0, x - b.x1}),
                                                       std::max({b.y0 - y, 0.0, y - b.y1})));
      publish_tf();
      if (k % 10 == 0) publish_scan();
      runtime->spin_some();
    }
    return done();
  }

  std::map<std::string, ParameterValue> parameters;  // the navigator's, beyond the defaults
  // A box dropped across the straight line to the goal once the base is on its way: the scans
  // see it, the base stops, plans round it and gets there.
  void go_round_a_box() {
    send_goal(8.5, 3.0, 0.0);
    ASSERT_TRUE(run(30, [&] { return x > 2.5; })) << "never got going";
    obstacles.push_back({4.6, 2.6, 5.4, 3.4});
    ASSERT_TRUE(run(90, [&] {
      return !statuses.empty() &&
             (statuses.back() == "reached" || statuses.back().rfind("failed", 0) == 0);
    }));
    EXPECT_EQ(statuses.back(), "reached");
    EXPECT_GE(plans, 2) << "no replanning";
    EXPECT_GT(min_box_gap, 0.30) << "the base centre came within its half-width of the box";
    // planning, following, planning (blocked), following, reached
    ASSERT_GE(statuses.size(), 5u);
    EXPECT_EQ(statuses[statuses.size() - 3], "planning");
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(time_from_ns(1'000'000'000));
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<nav_msgs::msg::OccupancyGrid>> map_pub;
  std::shared_ptr<Publisher<geometry_msgs::msg::PoseStamped>> goal_pub;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_pub, tf_static_pub;
  std::shared_ptr<Publisher<sensor_msgs::msg::LaserScan>> scan_pub;
  std::shared_ptr<Subscription<geometry_msgs::msg::Twist>> cmd_sub;
  std::shared_ptr<Subscription<std_msgs::msg::String>> status_sub;
  std::shared_ptr<Subscription<nav_msgs::msg::Path>> plan_sub;
  std::shared_ptr<Publisher<std_msgs::msg::Bool>> estop;
  geometry_msgs::msg::Twist cmd;
  std::size_t cmds = 0;  // cmd_vel/navigation messages
  std::vector<std::string> statuses;
  std::vector<Box> walls, obstacles;
  int plans = 0;
  double x = 1.5, y = 3.0, yaw = 0, min_box_gap = 1e9;
};

// describe() is what runs: every endpoint the navigator creates is a port its description lists,
// and every port it lists is created.
TEST_F(NavigatorTest, ItCreatesExactlyTheTopicsItDescribes) {
  const auto& description = ComponentRegistry::instance().get("mavi::Navigator").description;
  std::vector<Endpoint> endpoints;
  for (const ComponentContext* c : runtime->contexts())
    if (c->name() == "navigator") endpoints = c->endpoints();
  EXPECT_EQ(endpoints.size(), 10u);
  EXPECT_EQ(endpoint_mismatches(description, endpoints, true), std::vector<std::string>{});
}

TEST_F(NavigatorTest, PlansFollowsAndReachesAGoal) {
  send_goal(8.0, 2.0, M_PI / 2);
  ASSERT_TRUE(run(60, [&] {
    return !statuses.empty() &&
           (statuses.back() == "reached" || statuses.back().rfind("failed", 0) == 0);
  }));
  EXPECT_EQ(statuses.back(), "reached");
  EXPECT_NEAR(x, 8.0, 0.1);
  EXPECT_NEAR(y, 2.0, 0.1);
  EXPECT_NEAR(std::remainder(yaw - M_PI / 2, 2 * M_PI), 0.0, 0.1);
  EXPECT_EQ(plans, 1);
  EXPECT_EQ(cmd.linear().x(), 0.0);  // stopped at the goal
}

TEST_F(NavigatorTest, ABoxOnThePathStopsTheBaseAndTheNewPlanGoesRoundIt) { go_round_a_box(); }

// The emergency stop cancels the goal on its way (one zero command, then silence), refuses goals
// while it is engaged, and resumes nothing after the release: the next goal is a new one.
TEST_F(NavigatorTest, TheEmergencyStopCancelsTheGoalAndRefusesGoalsUntilReleased) {
  const auto emergency_stop = [&](bool engaged) {
    std_msgs::msg::Bool m;
    m.data(engaged);
    estop->publish(m);
  };
  send_goal(8.0, 3.0, 0.0);
  ASSERT_TRUE(run(30, [&] { return x > 2.5; })) << "never got going";
  ASSERT_EQ(statuses.back(), "following");
  emergency_stop(true);
  run(0.05, [] { return false; });
  EXPECT_EQ(statuses.back(), "cancelled: emergency stop");
  EXPECT_EQ(cmd.linear().x(), 0.0);
  EXPECT_EQ(cmd.angular().z(), 0.0);
  const std::size_t sent = cmds;
  const double stopped_at = x;
  send_goal(8.0, 3.0, 0.0);
  run(2, [] { return false; });
  EXPECT_EQ(statuses.back(), "failed: emergency stop engaged");
  EXPECT_EQ(cmds, sent) << "nothing on cmd_vel/navigation while engaged";
  EXPECT_EQ(x, stopped_at);
  emergency_stop(false);
  run(2, [] { return false; });
  EXPECT_EQ(statuses.back(), "failed: emergency stop engaged") << "the old goal is not resumed";
  EXPECT_EQ(cmds, sent);
  const std::size_t before = statuses.size();
  send_goal(8.0, 3.0, 0.0);
  run(0.02, [] { return false; });
  ASSERT_GT(statuses.size(), before);
  EXPECT_EQ(statuses[before], "planning") << "a new goal";
  ASSERT_TRUE(run(
      60, [&] { return statuses.back() == "reached" || statuses.back().rfind("failed", 0) == 0; }));
  EXPECT_EQ(statuses.back(), "reached");
  EXPECT_NEAR(x, 8.0, 0.1);
}

TEST_F(NavigatorTest, TheLaserMountIsTheScansFrameComposedThroughTf_static) {
  // tf_static as the robot state publisher sends it: one message with many children of
  // base_link, the laser below an intermediate frame, turned a quarter left then a quarter back
  // (only the composed mount is the identity the scans are cast with); the last child of
  // base_link is a camera, which a "parent is base_link" reading took for the laser's.
  const auto link = [](const std::string& parent, const std::string& child, double x, double y,
                       double yaw) {
    geometry_msgs::msg::TransformStamped t;
    t.header().frame_id(parent);
    t.child_frame_id(child);
    t.transform().translation().x(x);
    t.transform().translation().y(y);
    t.transform().rotation().w(std::cos(yaw / 2));
    t.transform().rotation().z(std::sin(yaw / 2));
    return t;
  };
  tf2_msgs::msg::TFMessage mounts;
  mounts.transforms().push_back(link("base_link", "laser_mast", 0, 0, M_PI / 2));
  mounts.transforms().push_back(link("laser_mast", "laser", 0, 0, -M_PI / 2));
  for (int n = 0; n < 12; ++n)
    mounts.transforms().push_back(link("base_link", "ultrasonic_" + std::to_string(n),
                                       0.3 * std::cos(n * M_PI / 6), 0.3 * std::sin(n * M_PI / 6),
                                       n * M_PI / 6));
  mounts.transforms().push_back(link("base_link", "camera", 1.0, 0.5, 1.0));
  tf_static_pub->publish(mounts);
  runtime->spin_some();
  go_round_a_box();
}

TEST_F(NavigatorTest, GoalsThatCannotBeReachedFailWithTheirReason) {
  send_goal(0.05, 3.0, 0.0);  // in the wall
  run(5, [&] { return !statuses.empty() && statuses.back().rfind("failed", 0) == 0; });
  EXPECT_NE(statuses.back().find("goal_in_collision"), std::string::npos) << statuses.back();
  send_goal(5.0, 3.0, 0.0, "odom");
  run(1, [] { return false; });
  EXPECT_NE(statuses.back().find("frame"), std::string::npos) << statuses.back();
  send_goal(std::nan(""), 3.0, 0.0);
  run(1, [] { return false; });
  EXPECT_NE(statuses.back().find("invalid_input"), std::string::npos) << statuses.back();
  EXPECT_EQ(cmd.linear().x(), 0.0);
}

TEST_F(NavigatorTest, TheFloorUnderTheBaseCountsAsFreeInAMapThatHasNotSeenIt) {
  // A SLAM map at the start: the cells under the base and round it unknown (its lidar is on top),
  // the rest of the room known free. Unknown counts as an obstacle; the base must still get out.
  publish_room(
      [&](double cx, double cy) { return std::abs(cx - x) < 0.5 && std::abs(cy - y) < 0.45; });
  runtime->spin_some();
  send_goal(6.0, 3.0, 0.0);
  ASSERT_TRUE(run(60, [&] {
    return !statuses.empty() &&
           (statuses.back() == "reached" || statuses.back().rfind("failed", 0) == 0);
  }));
  EXPECT_EQ(statuses.back(), "reached");
  EXPECT_NEAR(x, 6.0, 0.1);
}

// The same room, with a robot description whose base is 0.20 m × 0.20 m instead of 0.66 × 0.60.
class SmallBaseNavigatorTest : public NavigatorTest {
 protected:
  void SetUp() override {
    std::ifstream in(std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf");
    std::stringstream text;
    text << in.rdbuf();
    std::string urdf = text.str();
    const std::string box = "<box size=\"0.66 0.60 0.22\"/>";
    for (auto at = urdf.find(box); at != std::string::npos; at = urdf.find(box))
      urdf.replace(at, box.size(), "<box size=\"0.20 0.20 0.22\"/>");
    path = ::testing::TempDir() + "/small_base.urdf";
    std::ofstream(path) << urdf;
    parameters["urdf_file"] = path;
    NavigatorTest::SetUp();
  }
  std::string path;
};

TEST_F(NavigatorTest, AGoalWhereTheDescriptionsFootprintMeetsAWallIsInCollision) {
  // 0.25 m from the west wall's face: the base's half-length, 0.33 m, reaches into it.
  send_goal(0.35, 3.0, 0.0);
  run(5, [&] { return !statuses.empty() && statuses.back().rfind("failed", 0) == 0; });
  ASSERT_FALSE(statuses.empty());
  EXPECT_NE(statuses.back().find("goal_in_collision"), std::string::npos) << statuses.back();
}

TEST_F(SmallBaseNavigatorTest, ASmallerFootprintInTheDescriptionFitsWhereMavisDoesNot) {
  send_goal(0.35, 3.0, 0.0);  // half-length 0.10 m and the 0.09 m margin: clear of the wall
  ASSERT_TRUE(run(60, [&] {
    return !statuses.empty() &&
           (statuses.back() == "reached" || statuses.back().rfind("failed", 0) == 0);
  }));
  EXPECT_EQ(statuses.back(), "reached");
  EXPECT_NEAR(x, 0.35, 0.1);
}

}  // namespace
}  // namespace mavi::planner
