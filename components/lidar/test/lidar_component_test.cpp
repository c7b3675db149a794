// mavi::Lidar built as the bringup builds it, with no device behind its port: the endpoints its
// constructor creates are exactly the ports describe() declares. (Its behaviour against the
// simulated RPLIDAR is tests/lidar_test.cpp's.)
#include <gtest/gtest.h>
#include <unistd.h>

#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"

namespace mavi::lidar {
namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(LidarComponent, CreatesExactlyTheTopicsItDescribes) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  const auto& type = ComponentRegistry::instance().get("mavi::Lidar");
  // The constructor does not open the port (the timer does, retrying): none is needed here.
  runtime.add_component(
      "mavi::Lidar", "lidar",
      Parameters(type.description.parameters,
                 {{"port", "/tmp/mavi_lidar_component_test_" + std::to_string(getpid())}}, "test"));
  ASSERT_EQ(runtime.contexts().size(), 1u);
  const ComponentContext& lidar = *runtime.contexts().front();
  const auto mismatches = endpoint_mismatches(type.description, lidar.endpoints(), true);
  EXPECT_TRUE(mismatches.empty()) << joined(mismatches);
  ASSERT_EQ(lidar.endpoints().size(), 1u);
  EXPECT_EQ(lidar.endpoints()[0].topic, "scan");
  EXPECT_EQ(lidar.endpoints()[0].type, "sensor_msgs/msg/LaserScan");
}

}  // namespace
}  // namespace mavi::lidar
