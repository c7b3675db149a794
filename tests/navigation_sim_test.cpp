// Navigation on the simulated MAVI, in real time: the simulator, the DCM over the pty, the lidar,
// the robot state publisher (the laser's mount), the collision monitor and the locomotion behind
// it, the mapping localizing in the world's own map and the navigator. Five goals in the default
// flat, one after the other through its doors; and a box dropped on the path, which the base must
// stop for, plan round and pass. The ground truth must never bring the body closer to a wall (or
// the box) than the collision monitor's stop margin (kMargin).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <thread>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.hpp"
#include "mavi/mapping/map_io.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi_msgs/msg/SimObstacle.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "realtime_priorities.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

double seconds_of(const builtin_interfaces::msg::Time& t) { return t.sec() + 1e-9 * t.nanosec(); }

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, "test");
}

mapping::OccupancyGrid grid_of(const sim::OccupancyMap& world) {
  mapping::OccupancyGrid g;
  g.resolution = world.resolution();
  g.origin_x = world.origin_x();
  g.origin_y = world.origin_y();
  g.width = world.width();
  g.height = world.height();
  g.data.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const auto c = world.cell(x, y);
      g.data[static_cast<std::size_t>(y) * g.width + x] = c == sim::OccupancyMap::Cell::kFree ? 0
                                                          : c == sim::OccupancyMap::Cell::kOccupied
                                                              ? 100
                                                              : -1;
    }
  return g;
}

// Distance from the body (a rectangle of half sizes hl × hw at the pose) to the nearest blocked
// cell (its square) of the world.
double clearance(const sim::OccupancyMap& world, double x, double y, double yaw, double hl,
                 double hw) {
  const double r = world.resolution(), c = std::cos(yaw), s = std::sin(yaw);
  double best = 1e9;
  const int reach = static_cast<int>(std::ceil((std::hypot(hl, hw) + 0.3) / r));
  const int cx = static_cast<int>(std::floor((x - world.origin_x()) / r)),
            cy = static_cast<int>(std::floor((y - world.origin_y()) / r));
  for (int iy = cy - reach; iy <= cy + reach; ++iy)
    for (int ix = cx - reach; ix <= cx + reach; ++ix) {
      if (ix >= 0 && iy >= 0 && ix < world.width() && iy < world.height() &&
          world.cell(ix, iy) == sim::OccupancyMap::Cell::kFree)
        continue;
      // The cell's square against the body: the nearest of its corners and of the body's corners.
      const double x0 = world.origin_x() + ix * r, y0 = world.origin_y() + iy * r;
      double d = 1e9;
      for (double qx : {x0, x0 + r})
        for (double qy : {y0, y0 + r}) {  // a cell corner in the body's frame
          const double bx = c * (qx - x) + s * (qy - y), by = -s * (qx - x) + c * (qy - y);
          d = std::min(
              d, std::hypot(std::max(std::abs(bx) - hl, 0.0), std::max(std::abs(by) - hw, 0.0)));
        }
      for (double bx : {-hl, hl})
        for (double by : {-hw, hw}) {  // a body corner against the square
          const double wx = x + c * bx - s * by, wy = y + s * bx + c * by;
          d = std::min(d, std::hypot(std::max({x0 - wx, 0.0, wx - x0 - r}),
                                     std::max({y0 - wy, 0.0, wy - y0 - r})));
        }
      best = std::min(best, d);
    }
  return best;
}

// The body's half sizes (the simulator's) and the margin it must keep: the collision monitor's stop
// margin, the distance the robot guarantees (mavi::CollisionMonitor's stop_margin). The navigator
// plans with 0.09 m and keeps more where there is room; the localization's error (1 cm on average,
// 6 cm at worst) and the follower eat into that, and the monitor, on the sensors, holds the rest.
constexpr double kHalfLength = 0.33, kHalfWidth = 0.30, kMargin = 0.05;

// The simulated robot with the whole navigation stack, and what the test sees of it.
class SimulatedNavigation {
 public:
  explicit SimulatedNavigation(const std::vector<double>& start)
      : world_(sim::OccupancyMap::load(find_params_file("worlds/flat.yaml", "world"))),
        dir_(std::filesystem::temp_directory_path() / ("mavi_nav_" + std::to_string(getpid()))) {
    std::filesystem::create_directories(dir_);
    const mapping::OccupancyGrid grid = grid_of(world_);
    mapping::save_map(grid, (dir_ / "flat.yaml").string());
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    runtime_ = std::make_unique<Runtime>(options);
    Runtime& runtime = *runtime_;
    const std::string link = (dir_ / "bus").string(), lidar_link = (dir_ / "lidar").string();
    runtime.add_component(
        "mavi::Simulator", "sim",
        resolve("mavi::Simulator",
                {{"link", link},
                 {"lidar_link", lidar_link},
                 {"start_pose", start},
                 {"camera_rate_hz", 0.0},
                 {"status_period_s", 0.0},
                 {"seed", std::int64_t{3}},
                 {"realtime_priority", std::int64_t{mavi::testing::kDevicePriority}}}));
    runtime.executor("control",
                     ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
    runtime.add_component("mavi::Dcm", "dcm",
                          resolve("mavi::Dcm", {{"port", link}, {"torque_on_start", true}}),
                          "control");
    runtime.add_component("mavi::CollisionMonitor", "collision_monitor",
                          resolve("mavi::CollisionMonitor", {}), "control");
    runtime.add_component("mavi::Locomotion", "locomotion", resolve("mavi::Locomotion", {}),
                          "control");
    runtime.add_component("mavi::Lidar", "lidar", resolve("mavi::Lidar", {{"port", lidar_link}}));
    // The laser's mount (tf_static) comes from the robot description, as in params/sim.yaml.
    runtime.add_component("mavi::RobotStatePublisher", "robot_state_publisher",
                          resolve("mavi::RobotStatePublisher", {}));
    runtime.add_component(
        "mavi::Mapping", "mapping",
        resolve("mavi::Mapping", {{"map_file", (dir_ / "flat.yaml").string()},
                                  {"slam_file", std::string("localization.yaml")},
                                  {"initial_pose", start},
                                  {"initial_spread", std::vector<double>{0.02, 0.02, 0.01}}}));
    // The goal timeout is the test's (go_to's limit): how fast the base gets there is not what this
    // test measures, and on this shared VM a door passed at the monitor's slow speed has taken
    // over 150 s when the bus lost replies.
    runtime.add_component(
        "mavi::Navigator", "navigator",
        resolve("mavi::Navigator",
                {{"max_speed", 0.5}, {"lookahead", 0.25}, {"goal_timeout_s", 600.0}}));
    ComponentContext& test = runtime.create_context("test");
    subscriptions_.push_back(test.create_subscription<nav_msgs::msg::Odometry>(
        "sim/ground_truth", Qos::reliable(10),
        [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
          const auto& q = m->pose().pose().orientation();
          std::lock_guard<std::mutex> lock(mutex_);
          truth_.push_back({m->pose().pose().position().x(), m->pose().pose().position().y(),
                            2 * std::atan2(q.z(), q.w())});
          truth_stamps_.push_back(seconds_of(m->header().stamp()));
        }));
    subscriptions_.push_back(
        test.create_subscription<geometry_msgs::msg::PoseWithCovarianceStamped>(
            "pose", Qos::reliable(10),
            [this](std::shared_ptr<const geometry_msgs::msg::PoseWithCovarianceStamped> m) {
              std::lock_guard<std::mutex> lock(mutex_);
              const auto& q = m->pose().pose().orientation();
              estimates_.push_back({seconds_of(m->header().stamp()),
                                    m->pose().pose().position().x(),
                                    m->pose().pose().position().y(), 2 * std::atan2(q.z(), q.w())});
            }));
    subscriptions_.push_back(test.create_subscription<std_msgs::msg::String>(
        "navigation/status", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::String> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          status_ = m->data();
          statuses_.push_back(status_);
          note("navigation: " + status_);
        }));
    subscriptions_.push_back(test.create_subscription<std_msgs::msg::String>(
        "collision_monitor/state", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::String> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          note("monitor: " + m->data());
        }));
    // What stops a base that should move, for a failure's message.
    subscriptions_.push_back(test.create_subscription<std_msgs::msg::Bool>(
        "locomotion/stalled", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          note(std::string("locomotion: ") + (m->data() ? "stalled" : "not stalled"));
        }));
    subscriptions_.push_back(test.create_subscription<std_msgs::msg::Bool>(
        "dcm/torque_enabled", Qos::latched(1),
        [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          note(std::string("dcm: torque ") + (m->data() ? "on" : "off"));
        }));
    subscriptions_.push_back(test.create_subscription<nav_msgs::msg::Path>(
        "plan", Qos::latched(1), [this](std::shared_ptr<const nav_msgs::msg::Path> m) {
          std::vector<std::array<double, 3>> plan;
          for (const auto& p : m->poses())
            plan.push_back(
                {p.pose().position().x(), p.pose().position().y(),
                 2 * std::atan2(p.pose().orientation().z(), p.pose().orientation().w())});
          std::lock_guard<std::mutex> lock(mutex_);
          plans_.push_back(std::move(plan));
        }));
    map_pub_ = test.create_publisher<nav_msgs::msg::OccupancyGrid>("map", Qos::latched(1));
    goal_pub_ =
        test.create_publisher<geometry_msgs::msg::PoseStamped>("goal_pose", Qos::reliable(10));
    obstacle_pub_ =
        test.create_publisher<mavi_msgs::msg::SimObstacle>("sim/obstacle", Qos::reliable(10));
    runtime.start();
    nav_msgs::msg::OccupancyGrid m;
    m.header().frame_id("map");
    m.info().resolution(static_cast<float>(grid.resolution));
    m.info().width(static_cast<std::uint32_t>(grid.width));
    m.info().height(static_cast<std::uint32_t>(grid.height));
    m.info().origin().position().x(grid.origin_x);
    m.info().origin().position().y(grid.origin_y);
    m.info().origin().orientation().w(1);
    m.data(grid.data);
    map_pub_->publish(m);
    std::this_thread::sleep_for(
        2s);  // the DCM starts, the lidar spins up, the localization settles
  }
  ~SimulatedNavigation() {
    write_trace();
    runtime_->stop();
    std::filesystem::remove_all(dir_);
  }

  // Publishes the goal and waits for reached or failed (at most `limit`): the final status.
  // `during` is called every 100 ms with the newest true pose.
  std::string go_to(double x, double y, double yaw, std::chrono::seconds limit,
                    const std::function<void(const std::array<double, 3>&)>& during = {}) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.clear();
    }
    geometry_msgs::msg::PoseStamped goal;
    goal.header().frame_id("map");
    goal.pose().position().x(x);
    goal.pose().position().y(y);
    goal.pose().orientation().w(std::cos(yaw / 2));
    goal.pose().orientation().z(std::sin(yaw / 2));
    goal_pub_->publish(goal);
    for (auto waited = 0ms; waited < limit; waited += 100ms) {
      std::this_thread::sleep_for(100ms);
      std::array<double, 3> now{};
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (status_ == "reached" || status_.rfind("failed", 0) == 0) return status_;
        if (!truth_.empty()) now = truth_.back();
      }
      if (during) during(now);
    }
    return "timeout";
  }

  void place_box(const std::string& name, double min_x, double min_y, double max_x, double max_y) {
    mavi_msgs::msg::SimObstacle box;
    box.name(name);
    box.min_x(min_x), box.min_y(min_y), box.max_x(max_x), box.max_y(max_y);
    obstacle_pub_->publish(box);
    // The same cells in the test's copy of the world (those whose centres are in the box).
    const double r = world_.resolution();
    for (int iy = 0; iy < world_.height(); ++iy)
      for (int ix = 0; ix < world_.width(); ++ix) {
        const double cx = world_.origin_x() + (ix + 0.5) * r,
                     cy = world_.origin_y() + (iy + 0.5) * r;
        if (cx >= min_x && cx <= max_x && cy >= min_y && cy <= max_y)
          world_.set(ix, iy, sim::OccupancyMap::Cell::kOccupied);
      }
  }

  std::array<double, 3> truth() {
    std::lock_guard<std::mutex> lock(mutex_);
    return truth_.empty() ? std::array<double, 3>{NAN, NAN, NAN} : truth_.back();
  }
  std::vector<std::string> statuses() {
    std::lock_guard<std::mutex> lock(mutex_);
    return statuses_;
  }
  // The body's least clearance from the world so far (every 5th pose: 20 Hz).
  double closest_approach() {
    std::lock_guard<std::mutex> lock(mutex_);
    double worst = 1e9;
    for (std::size_t i = 0; i < truth_.size(); i += 5)
      worst = std::min(worst, clearance(world_, truth_[i][0], truth_[i][1], truth_[i][2],
                                        kHalfLength, kHalfWidth));
    return worst;
  }
  // How far the localization's pose was from the truth at its stamp: mean and largest, m.
  std::pair<double, double> localization_error() {
    std::lock_guard<std::mutex> lock(mutex_);
    double sum = 0, worst = 0;
    std::size_t n = 0;
    for (const auto& [t, x, y, yaw] : estimates_) {
      const auto it = std::lower_bound(truth_stamps_.begin(), truth_stamps_.end(), t);
      if (it == truth_stamps_.end() || *it - t > 0.011) continue;
      const auto& p = truth_[static_cast<std::size_t>(it - truth_stamps_.begin())];
      const double e = std::hypot(p[0] - x, p[1] - y);
      sum += e, worst = std::max(worst, e), ++n;
    }
    return {n ? sum / static_cast<double>(n) : NAN, worst};
  }
  // The closest approach and the localization's error, for a failure's message.
  std::string summary() {
    const double closest = closest_approach();
    const auto [mean_error, worst_error] = localization_error();
    char text[160];
    std::snprintf(text, sizeof text,
                  "closest approach %.3f m; localization error mean %.3f m, largest %.3f m",
                  closest, mean_error, worst_error);
    return text;
  }
  // With MAVI_NAV_TRACE=<prefix> set, writes <prefix><test name>_truth.csv (x y yaw stamp at 100
  // Hz), <prefix>estimates.csv (stamp x y yaw of the localization) and <prefix>plans.csv (plan
  // number, x y yaw): to look at a run.
  void write_trace() {
    const char* trace = std::getenv("MAVI_NAV_TRACE");
    if (!trace) return;
    const std::string prefix =
        std::string(trace) + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_";
    std::lock_guard<std::mutex> lock(mutex_);
    if (FILE* f = std::fopen((prefix + "truth.csv").c_str(), "w")) {
      for (std::size_t i = 0; i < truth_.size(); ++i)
        std::fprintf(f, "%.4f %.4f %.4f %.3f\n", truth_[i][0], truth_[i][1], truth_[i][2],
                     truth_stamps_[i]);
      std::fclose(f);
    }
    if (FILE* f = std::fopen((prefix + "estimates.csv").c_str(), "w")) {
      for (const auto& e : estimates_)
        std::fprintf(f, "%.4f %.4f %.4f %.4f\n", e[0], e[1], e[2], e[3]);
      std::fclose(f);
    }
    if (FILE* f = std::fopen((prefix + "plans.csv").c_str(), "w")) {
      for (std::size_t i = 0; i < plans_.size(); ++i)
        for (const auto& t : plans_[i])
          std::fprintf(f, "%zu %.4f %.4f %.4f\n", i, t[0], t[1], t[2]);
      std::fclose(f);
    }
  }
  // The last events, with where the base truly was: for a failure's message.
  std::string recent_events() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string out;
    for (std::size_t i = events_.size() > 30 ? events_.size() - 30 : 0; i < events_.size(); ++i)
      out += "  " + events_[i] + "\n";
    return out;
  }

 private:
  void note(const std::string& what) {  // with mutex_ held
    char where[80] = "(no truth yet)";
    if (!truth_.empty())
      std::snprintf(where, sizeof where, "at (%.3f, %.3f, %.3f)", truth_.back()[0],
                    truth_.back()[1], truth_.back()[2]);
    events_.push_back(std::string(where) + " " + what);
  }

  sim::OccupancyMap world_;
  std::filesystem::path dir_;
  std::unique_ptr<Runtime> runtime_;
  std::mutex mutex_;
  std::vector<std::array<double, 3>> truth_;
  std::vector<double> truth_stamps_;
  std::vector<std::array<double, 4>> estimates_;  // stamp, x, y, yaw
  std::vector<std::vector<std::array<double, 3>>> plans_;
  std::string status_;
  std::vector<std::string> statuses_, events_;
  std::vector<std::shared_ptr<void>> subscriptions_;
  std::shared_ptr<Publisher<nav_msgs::msg::OccupancyGrid>> map_pub_;
  std::shared_ptr<Publisher<geometry_msgs::msg::PoseStamped>> goal_pub_;
  std::shared_ptr<Publisher<mavi_msgs::msg::SimObstacle>> obstacle_pub_;
};

TEST(NavigationSim, ReachesFiveGoalsInTheFlatAndKeepsTheMarginFromEveryWall) {
  SimulatedNavigation robot({1.0, 7.25, 0.0});
  // Through the corridor's doors: the north-west room, the bathroom, the study, the kitchen,
  // and through the door between the two northern rooms.
  const std::array<std::array<double, 3>, 5> goals{{{4.5, 10.5, M_PI / 2},
                                                    {10.0, 3.5, 0.0},
                                                    {16.0, 4.0, -M_PI / 2},
                                                    {15.0, 12.5, M_PI},
                                                    {10.5, 12.5, M_PI}}};
  for (std::size_t g = 0; g < goals.size(); ++g) {
    const std::string final = robot.go_to(goals[g][0], goals[g][1], goals[g][2], 300s);
    const auto at = robot.truth();
    ASSERT_EQ(final, "reached") << "goal " << g << " (" << goals[g][0] << ", " << goals[g][1]
                                << "); the truth: (" << at[0] << ", " << at[1] << ", " << at[2]
                                << "); " << robot.summary() << "\n"
                                << robot.recent_events();
    EXPECT_NEAR(at[0], goals[g][0], 0.15) << "goal " << g;
    EXPECT_NEAR(at[1], goals[g][1], 0.15) << "goal " << g;
  }
  std::printf("%s\n", robot.summary().c_str());
  EXPECT_GE(robot.closest_approach(), kMargin);
}

TEST(NavigationSim, ABoxDroppedOnThePathMakesItStopPlanRoundAndArrive) {
  SimulatedNavigation robot({1.0, 7.25, 0.0});
  // Along the corridor (y 6.55 … 7.95). Once the base has passed x = 2.5, a box appears at
  // x 4.5 … 4.9 from the northern wall down to y = 7.45: the planned line at y ≈ 7.25 is blocked,
  // the 0.90 m left beside the box is not.
  bool placed = false;
  const std::string final = robot.go_to(8.0, 7.25, 0.0, 180s, [&](const std::array<double, 3>& at) {
    if (!placed && at[0] > 2.5) {
      robot.place_box("crate", 4.5, 7.45, 4.9, 8.0);
      placed = true;
    }
  });
  const auto at = robot.truth();
  ASSERT_TRUE(placed);
  ASSERT_EQ(final, "reached") << "the truth: (" << at[0] << ", " << at[1] << ", " << at[2] << "); "
                              << robot.summary() << "\n"
                              << robot.recent_events();
  EXPECT_NEAR(at[0], 8.0, 0.15);
  EXPECT_NEAR(at[1], 7.25, 0.15);
  // It planned again once the box was seen: planning, following, ..., planning, following, reached.
  const auto statuses = robot.statuses();
  EXPECT_GE(std::count(statuses.begin(), statuses.end(), "planning"), 2) << robot.recent_events();
  std::printf("%s\n", robot.summary().c_str());
  EXPECT_GE(robot.closest_approach(), kMargin);
}

}  // namespace
