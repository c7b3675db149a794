// The lidar driver against the simulated RPLIDAR A2 over a real pty: rate, geometry (a known wall
// at a known pose), garbage in the stream and a device restart in the middle of a scan.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <mutex>
#include <thread>

#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/rplidar_emulator.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

const std::string kFlat = std::string(MAVI_SOURCE_DIR) + "/params/worlds/flat.yaml";

float range_at(const sensor_msgs::msg::LaserScan& s, double angle) {
  const auto i = static_cast<long>(std::lround((angle - s.angle_min()) / s.angle_increment()));
  return s.ranges()[static_cast<std::size_t>(
      ((i % static_cast<long>(s.ranges().size())) + s.ranges().size()) % s.ranges().size())];
}

class LidarOnEmulator : public ::testing::Test {
 protected:
  void SetUp() override {
    map = std::make_unique<sim::OccupancyMap>(sim::OccupancyMap::load(kFlat));
    link = "/tmp/mavi_lidar_test_" + std::to_string(getpid());
    sim::RplidarOptions o;
    o.dropout = 0;  // every bin of the known walls is checked
    o.glancing_dropout = 0;
    emulator = std::make_unique<sim::RplidarEmulator>(
        *map,
        [] {
          return Pose2D{1.0, 7.25, 0.0};
        },
        sim::LidarMount{0.15, 0, 0}, o, link);
    serving = std::thread([this] { emulator->run(stop); });
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    runtime = std::make_unique<Runtime>(options);
    const auto& type = ComponentRegistry::instance().get("mavi::Lidar");
    runtime->add_component("mavi::Lidar", "lidar",
                           Parameters(type.description.parameters, {{"port", link}}, "test"));
    sub = runtime->create_context("test").create_subscription<sensor_msgs::msg::LaserScan>(
        "scan", Qos::reliable(100), [this](std::shared_ptr<const sensor_msgs::msg::LaserScan> m) {
          std::lock_guard<std::mutex> lock(mutex);
          scans.push_back(*m);
        });
    runtime->start();
  }
  void TearDown() override {
    runtime->stop();
    stop = true;
    serving.join();
  }
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex);
    return scans.size();
  }
  Diagnostics::Report report() {
    for (const ComponentContext* c : runtime->contexts()) {
      if (c->name() == "lidar") return c->diagnostics().report();
    }
    return {};
  }
  // Every finite range of the scans from `first` on is where the flat's walls are.
  void expect_true_geometry(std::size_t first) {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_GT(scans.size(), first);
    for (std::size_t k = first; k < scans.size(); ++k) {
      const auto& s = scans[k];
      for (std::size_t i = 0; i < s.ranges().size(); ++i) {
        if (!std::isfinite(s.ranges()[i])) continue;
        const double angle = s.angle_min() + static_cast<double>(i) * s.angle_increment();
        // The true range near the bin's centre: the sample may be up to half a bin off it, plus
        // the 1/64° of the protocol's angle, and near a corner or a door edge that changes the
        // range: compare along the whole bin, edges included.
        // Range noise: σ = 2 mm + 0.5 % of the range; allow 5 σ.
        double best = 1e9;
        const double q = (1.0 / 64) * M_PI / 180 / s.angle_increment();
        for (double da : {-0.5 - q, -0.4, -0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5 + q}) {
          const double truth = map->raycast(1.15, 7.25, angle + da * s.angle_increment(), 12.0);
          best = std::min(best, std::fabs(truth - s.ranges()[i]) / (0.01 + 0.025 * truth));
        }
        ASSERT_LT(best, 1.0) << "scan " << k << " bin " << i << ": " << s.ranges()[i];
      }
    }
  }

  std::unique_ptr<sim::OccupancyMap> map;
  std::string link;
  std::unique_ptr<sim::RplidarEmulator> emulator;
  std::atomic<bool> stop{false};
  std::thread serving;
  std::unique_ptr<Runtime> runtime;
  std::shared_ptr<Subscription<sensor_msgs::msg::LaserScan>> sub;
  std::mutex mutex;
  std::vector<sensor_msgs::msg::LaserScan> scans;
};

TEST_F(LidarOnEmulator, ScansTheKnownWallsAtTenHertz) {
  std::this_thread::sleep_for(2500ms);
  const std::size_t n = count();
  EXPECT_GE(n, 20u);  // 10 Hz for 2.5 s, less the start-up and the first partial revolution
  EXPECT_LE(n, 26u);
  std::lock_guard<std::mutex> lock(mutex);
  const auto& s = scans.back();
  EXPECT_EQ(s.header().frame_id(), "laser");
  EXPECT_EQ(s.ranges().size(), 200u);
  EXPECT_NEAR(s.scan_time(), 0.1, 0.01);
  // In the corridor: walls 0.70 m to the left and right, the flat's west wall 1.10 m behind.
  EXPECT_NEAR(range_at(s, M_PI / 2), 0.70, 0.03);
  EXPECT_NEAR(range_at(s, -M_PI / 2), 0.70, 0.03);
  EXPECT_NEAR(range_at(s, M_PI), 1.10, 0.03);
  EXPECT_TRUE(std::isinf(range_at(s, 0.0)));  // 18.8 m along the corridor: beyond 12 m
}

TEST_F(LidarOnEmulator, GarbageAndARestartMidScanNeverShowUpInAScan) {
  std::this_thread::sleep_for(1000ms);
  for (int i = 0; i < 10; ++i) {
    emulator->inject_garbage(200);
    std::this_thread::sleep_for(60ms);
  }
  emulator->power_cycle();  // the scan stops; the driver must notice and start it again
  std::this_thread::sleep_for(2500ms);
  const std::size_t before = count();
  std::this_thread::sleep_for(1000ms);
  EXPECT_GE(count() - before, 8u) << "scanning again at 10 Hz after the restart";
  expect_true_geometry(0);
  const auto r = report();
  EXPECT_GE(std::stod(r.values.at("restarts")), 1.0);
  EXPECT_GT(std::stod(r.values.at("rejected_bytes")), 0.0);
  EXPECT_EQ(r.message, "scanning");
}

}  // namespace
