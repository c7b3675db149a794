#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "mavi/runtime/dds_transport.hpp"
#include "mavi/runtime/qos.hpp"

namespace mavi {
namespace {

TEST(Qos, PresetsMatchRclcpp) {
  EXPECT_EQ(Qos::sensor_data().reliability, Qos::Reliability::kBestEffort);
  EXPECT_EQ(Qos::sensor_data().depth, 5);
  EXPECT_EQ(Qos::latched().durability, Qos::Durability::kTransientLocal);
  EXPECT_EQ(Qos::latched().depth, 1);
}

TEST(QosOverrides, OnlyTheGivenFieldsReplaceTheCodeDefault) {
  const auto overrides = QosOverrides::from_yaml(
      YAML::Load("{map: {durability: transient_local, depth: 1}, scan: {deadline_s: 0.2}}"),
      "l.yaml");
  const Qos map = overrides.apply("map", Qos::reliable(10));
  EXPECT_EQ(map.durability, Qos::Durability::kTransientLocal);
  EXPECT_EQ(map.depth, 1);
  EXPECT_EQ(map.reliability, Qos::Reliability::kReliable);
  EXPECT_EQ(overrides.apply("scan", Qos::sensor_data()).deadline, std::chrono::milliseconds(200));
  EXPECT_EQ(overrides.apply("other", Qos::sensor_data()), Qos::sensor_data());
}

TEST(QosOverrides, TyposAreErrorsWithFileAndLine) {
  try {
    QosOverrides::from_yaml(YAML::Load("map:\n  durabilty: transient_local\n"), "l.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("l.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("durabilty"), std::string::npos) << e.what();
  }
  EXPECT_THROW(QosOverrides::from_yaml(YAML::Load("map: {depth: 0}"), "l"), std::runtime_error);
  EXPECT_THROW(QosOverrides::from_yaml(YAML::Load("map: {reliability: sure}"), "l"),
               std::runtime_error);
}

TEST(DdsTopicName, FollowsRos2) {
  EXPECT_EQ(dds_topic_name("scan"), "rt/scan");
  EXPECT_EQ(dds_topic_name("/robot/scan"), "rt/robot/scan");
}

}  // namespace
}  // namespace mavi
