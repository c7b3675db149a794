// mavi::Mapping in a runtime: synthetic scans and odometry of the loop world in, the pose, the
// map -> odom transform and the map out; bad scans and a misspelt parameter refused.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "geometry_msgs/msg/PoseWithCovarianceStamped.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "synthetic_world.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::mapping {
namespace {

using namespace std::chrono_literals;

builtin_interfaces::msg::Time stamp_of(double t) {
  builtin_interfaces::msg::Time s;
  s.sec(static_cast<std::int32_t>(std::floor(t)));
  s.nanosec(static_cast<std::uint32_t>(std::lround((t - std::floor(t)) * 1e9)));
  return s;
}

double yaw_of(const geometry_msgs::msg::Quaternion& q) { return 2 * std::atan2(q.z(), q.w()); }

class MappingComponentTest : public ::testing::Test {
 protected:
  // `mounts`: what tf_static holds; by default base_link -> laser, the identity.
  void start(std::map<std::string, ParameterValue> values,
             std::optional<tf2_msgs::msg::TFMessage> mounts = std::nullopt) {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::Mapping");
    runtime->add_component("mavi::Mapping", "mapping",
                           Parameters(type.description.parameters, values, "test"));
    auto& ctx = runtime->create_context("test");
    scans = ctx.create_publisher<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data());
    odom = ctx.create_publisher<nav_msgs::msg::Odometry>("odom", Qos::reliable(50));
    tf_static = ctx.create_publisher<tf2_msgs::msg::TFMessage>("tf_static", Qos::latched(10));
    poses = ctx.create_subscription<geometry_msgs::msg::PoseWithCovarianceStamped>(
        "pose", Qos::reliable(10),
        [this](std::shared_ptr<const geometry_msgs::msg::PoseWithCovarianceStamped> m) {
          last_pose = *m;
          ++pose_count;
        });
    tf = ctx.create_subscription<tf2_msgs::msg::TFMessage>(
        "tf", Qos::reliable(100), [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
          for (const auto& t : m->transforms())
            if (t.header().frame_id() == "map" && t.child_frame_id() == "odom")
              last_map_to_odom = t;
        });
    maps = ctx.create_subscription<nav_msgs::msg::OccupancyGrid>(
        "map", Qos::latched(1), [this](std::shared_ptr<const nav_msgs::msg::OccupancyGrid> m) {
          last_map = *m;
          ++map_count;
        });
    runtime->start(false);
    if (!mounts) {
      mounts.emplace();
      mounts->transforms().push_back(transform("base_link", "laser", 0, 0, 0, 0));
    }
    tf_static->publish(*mounts);
    runtime->spin_some();
  }
  static geometry_msgs::msg::TransformStamped transform(const std::string& parent,
                                                        const std::string& child, double x,
                                                        double y, double z, double yaw) {
    geometry_msgs::msg::TransformStamped t;
    t.header().frame_id(parent);
    t.child_frame_id(child);
    t.transform().translation().x(x);
    t.transform().translation().y(y);
    t.transform().translation().z(z);
    t.transform().rotation().w(std::cos(yaw / 2));
    t.transform().rotation().z(std::sin(yaw / 2));
    return t;
  }
  void TearDown() override {
    if (runtime) runtime->stop();
  }
  // Publishes the odometry and the scan at its stamp; waits for the scan's pose (or a timeout).
  bool feed(const ScanInput& s, const std::string& frame = "laser") {
    nav_msgs::msg::Odometry o;
    o.header().stamp(stamp_of(s.stamp));
    o.header().frame_id("odom");
    o.pose().pose().position().x(s.odom.x);
    o.pose().pose().position().y(s.odom.y);
    o.pose().pose().orientation().w(std::cos(s.odom.yaw / 2));
    o.pose().pose().orientation().z(std::sin(s.odom.yaw / 2));
    odom->publish(o);
    runtime->spin_some();
    sensor_msgs::msg::LaserScan m;
    m.header().stamp(stamp_of(s.stamp));
    m.header().frame_id(frame);
    m.angle_min(static_cast<float>(s.angle_min));
    m.angle_increment(static_cast<float>(s.angle_increment));
    m.angle_max(static_cast<float>(s.angle_min + s.angle_increment * (s.ranges.size() - 1)));
    m.range_min(0.1f);
    m.range_max(static_cast<float>(s.max_range));
    m.ranges(s.ranges);
    const std::size_t before = pose_count;
    scans->publish(m);
    const auto deadline = std::chrono::steady_clock::now() + 2s;  // a scan takes milliseconds
    while (pose_count == before && std::chrono::steady_clock::now() < deadline) {
      runtime->spin_some();
      std::this_thread::sleep_for(1ms);
    }
    return pose_count > before;
  }

  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Publisher<sensor_msgs::msg::LaserScan>> scans;
  std::shared_ptr<Publisher<nav_msgs::msg::Odometry>> odom;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_static;
  std::shared_ptr<Subscription<geometry_msgs::msg::PoseWithCovarianceStamped>> poses;
  std::shared_ptr<Subscription<tf2_msgs::msg::TFMessage>> tf;
  std::shared_ptr<Subscription<nav_msgs::msg::OccupancyGrid>> maps;
  geometry_msgs::msg::PoseWithCovarianceStamped last_pose;
  std::optional<geometry_msgs::msg::TransformStamped> last_map_to_odom;
  nav_msgs::msg::OccupancyGrid last_map;
  std::size_t pose_count = 0, map_count = 0;
};

TEST_F(MappingComponentTest, MapsTheLoopWorldAndPublishesPoseTransformAndMap) {
  const testing::SyntheticRun run =
      testing::simulate(testing::loop_world(), testing::loop_path(), 5);
  const Pose2D first = run.truth.front();
  start(
      {{"initial_pose", std::vector<double>{first.x, first.y, first.yaw}}, {"map_period_s", 1.0}});
  const std::size_t n = 260;  // along the first long side, round the corner and up the next
  for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(feed(run.scans[i])) << "no pose for scan " << i;
  const Pose2D truth = run.truth[n - 1];
  const auto& p = last_pose.pose().pose();
  EXPECT_EQ(last_pose.header().frame_id(), "map");
  EXPECT_NEAR(p.position().x(), truth.x, 0.08);
  EXPECT_NEAR(p.position().y(), truth.y, 0.08);
  EXPECT_NEAR(wrap_angle(yaw_of(p.orientation()) - truth.yaw), 0.0, 0.02);
  EXPECT_GT(last_pose.pose().covariance()[0], 0.0);
  EXPECT_TRUE(std::isfinite(last_pose.pose().covariance()[35]));
  // map -> odom ⊕ odom -> base_link is the pose in map.
  ASSERT_TRUE(last_map_to_odom.has_value());
  const auto& tr = last_map_to_odom->transform();
  const Pose2D chained =
      compose(Pose2D{tr.translation().x(), tr.translation().y(), yaw_of(tr.rotation())},
              run.scans[n - 1].odom);
  EXPECT_NEAR(chained.x, p.position().x(), 1e-6);
  EXPECT_NEAR(chained.y, p.position().y(), 1e-6);
  // The map: published (stamps span 26 s: at most one a second) with walls and free space.
  for (int k = 0; k < 100 && map_count == 0; ++k)
    runtime->spin_some(), std::this_thread::sleep_for(1ms);
  ASSERT_GE(map_count, 2u);
  EXPECT_LE(map_count, 27u);
  EXPECT_EQ(last_map.header().frame_id(), "map");
  EXPECT_FLOAT_EQ(last_map.info().resolution(), 0.05f);
  ASSERT_EQ(last_map.data().size(),
            static_cast<std::size_t>(last_map.info().width()) * last_map.info().height());
  std::size_t occupied = 0, free = 0;
  for (std::int8_t v : last_map.data()) occupied += v == 100, free += v == 0;
  EXPECT_GT(occupied, 500u);
  EXPECT_GT(free, 5000u);
}

TEST_F(MappingComponentTest, ScansWithoutOdometryOrInAnotherFrameOrBrokenAreSkipped) {
  const testing::SyntheticRun run =
      testing::simulate(testing::loop_world(), testing::loop_path(), 5);
  start({});
  ASSERT_TRUE(feed(run.scans[0]));
  EXPECT_FALSE(feed(run.scans[1], "camera")) << "a scan in a frame without a mount was used";
  ScanInput broken = run.scans[2];
  broken.angle_increment = 0.5;  // 360 beams of 0.5 rad: not a scan
  EXPECT_FALSE(feed(broken));
  ASSERT_TRUE(feed(run.scans[3]));  // and the component still works
  EXPECT_TRUE(std::isfinite(last_pose.pose().pose().position().x()));
}

TEST_F(MappingComponentTest, TheMountIsTheScansFrameComposedThroughTf_staticNotAnyChildOfBaseLink) {
  // As the robot state publisher sends it: one message with many children of base_link, the
  // laser below an intermediate frame. The mast is turned a quarter left and the laser a quarter
  // back, so only the composed mount is the identity in the plane that the scans were made with;
  // the last child of base_link, a camera, is what a "parent is base_link" reading took.
  tf2_msgs::msg::TFMessage mounts;
  mounts.transforms().push_back(transform("base_link", "laser_mast", 0, 0, 0.3, M_PI / 2));
  mounts.transforms().push_back(transform("laser_mast", "laser", 0, 0, 0, -M_PI / 2));
  for (int n = 0; n < 12; ++n)
    mounts.transforms().push_back(transform("base_link", "ultrasonic_" + std::to_string(n),
                                            0.3 * std::cos(n * M_PI / 6),
                                            0.3 * std::sin(n * M_PI / 6), 0.2, n * M_PI / 6));
  mounts.transforms().push_back(transform("base_link", "camera", 1.0, 0.5, 1.3, 1.0));
  const testing::SyntheticRun run =
      testing::simulate(testing::loop_world(), testing::loop_path(), 5);
  const Pose2D first = run.truth.front();
  start({{"initial_pose", std::vector<double>{first.x, first.y, first.yaw}}}, mounts);
  const std::size_t n = 100;
  for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(feed(run.scans[i])) << "no pose for scan " << i;
  const Pose2D truth = run.truth[n - 1];
  const auto& p = last_pose.pose().pose();
  EXPECT_NEAR(p.position().x(), truth.x, 0.08);
  EXPECT_NEAR(p.position().y(), truth.y, 0.08);
  EXPECT_NEAR(wrap_angle(yaw_of(p.orientation()) - truth.yaw), 0.0, 0.02);
}

// describe() is what runs: every endpoint the mapping creates is a port its description lists,
// and every port it lists is created; imu/body only with use_imu, as its condition says.
TEST_F(MappingComponentTest, ItCreatesExactlyTheTopicsItDescribes) {
  const auto& description = ComponentRegistry::instance().get("mavi::Mapping").description;
  const auto endpoints = [this] {
    for (const ComponentContext* c : runtime->contexts())
      if (c->name() == "mapping") return c->endpoints();
    return std::vector<Endpoint>{};
  };
  const auto has_imu = [&] {
    for (const Endpoint& e : endpoints())
      if (e.topic == "imu/body") return true;
    return false;
  };
  start({});
  EXPECT_EQ(endpoints().size(), 7u);
  EXPECT_EQ(endpoint_mismatches(description, endpoints(), true), std::vector<std::string>{});
  EXPECT_FALSE(has_imu());
  runtime->stop();
  start({{"use_imu", true}});
  EXPECT_EQ(endpoint_mismatches(description, endpoints(), true), std::vector<std::string>{});
  EXPECT_TRUE(has_imu());
}

TEST(MappingComponentParams, AMisspeltSlamParameterIsAnError) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("mavi_slam_params_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "slam.yaml";
  std::ofstream(file) << "particles: 10\nlinear_updte: 0.3\n";
  RuntimeOptions options;
  options.enable_dds = false;
  Runtime runtime(options);
  const auto& type = ComponentRegistry::instance().get("mavi::Mapping");
  try {
    runtime.add_component(
        "mavi::Mapping", "mapping",
        Parameters(type.description.parameters, {{"slam_file", file.string()}}, "test"));
    FAIL() << "the misspelt name was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("linear_updte"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mavi::mapping
