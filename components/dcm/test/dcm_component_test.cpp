// mavi::Dcm built as the bringup builds it, with no bus behind its port: the endpoints its
// constructor creates are exactly the ports describe() declares (one range topic per ultrasonic
// module of the bus layout), what it latches before any device answers, and the bus layouts it
// refuses.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>

#include "mavi/dcm/bus_layout.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace mavi::dcm {
namespace {

using namespace std::chrono_literals;
using Dir = TopicDescription::Direction;

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

class DcmComponentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    options.clock = clock;
    runtime = std::make_unique<Runtime>(options);
    // The bus is never there: the constructor does not open the port, on_start fails to and
    // keeps retrying, which is all these tests need.
    runtime->add_component(
        "mavi::Dcm", "dcm",
        Parameters(type().description.parameters,
                   {{"port", "/tmp/mavi_dcm_component_test_" + std::to_string(getpid())}}, "test"));
  }
  void TearDown() override { runtime->stop(); }

  static const ComponentType& type() { return ComponentRegistry::instance().get("mavi::Dcm"); }
  const ComponentContext& dcm() const {
    for (const ComponentContext* c : runtime->contexts()) {
      if (c->name() == "dcm") return *c;
    }
    throw std::logic_error("no dcm context");
  }

  std::shared_ptr<SimClock> clock = std::make_shared<SimClock>(Time(std::chrono::seconds(10)));
  std::unique_ptr<Runtime> runtime;
};

TEST_F(DcmComponentTest, CreatesExactlyTheTopicsItDescribes) {
  EXPECT_TRUE(endpoint_mismatches(type().description, dcm().endpoints(), true).empty())
      << joined(endpoint_mismatches(type().description, dcm().endpoints(), true));

  // One range topic per ultrasonic module of the default layout, named after its role.
  std::set<std::string> expected, created;
  for (const DeviceSpec& spec :
       load_bus_layout(find_params_file("robot_bus.yaml", "bus_file")).devices) {
    if (spec.role.rfind("ultrasonic_", 0) == 0) expected.insert("range/" + spec.role);
  }
  for (const Endpoint& e : dcm().endpoints()) {
    if (e.declared == "range/ultrasonic_<n>") created.insert(e.topic);
  }
  EXPECT_EQ(expected.size(), 12u);
  EXPECT_EQ(created, expected);

  // The two topics of the torque contract, which a hand-kept describe() once left out elsewhere.
  auto declared = [](Dir direction, const std::string& topic) {
    for (const TopicDescription& t : type().description.topics) {
      if (t.direction == direction && t.topic == topic) return true;
    }
    return false;
  };
  EXPECT_TRUE(declared(Dir::kSubscribes, "dcm/torque"));
  EXPECT_TRUE(declared(Dir::kPublishes, "dcm/torque_enabled"));
  EXPECT_TRUE(declared(Dir::kPublishes, "dcm/wheels_driven"));
}

TEST_F(DcmComponentTest, LatchesTorqueOffAndWheelsNotDrivenBeforeAnyBus) {
  auto& probe = runtime->create_context("probe");
  runtime->start(false);
  // Subscribed after the start, with the ports' QoS (latched): the values must still come.
  std::optional<bool> torque, wheels;
  auto a = probe.create_subscription<std_msgs::msg::Bool>(
      "dcm/torque_enabled", Qos::latched(1),
      [&](std::shared_ptr<const std_msgs::msg::Bool> m) { torque = m->data(); });
  auto b = probe.create_subscription<std_msgs::msg::Bool>(
      "dcm/wheels_driven", Qos::latched(1),
      [&](std::shared_ptr<const std_msgs::msg::Bool> m) { wheels = m->data(); });
  clock->advance(10ms);
  runtime->spin_some();
  ASSERT_TRUE(torque.has_value());
  ASSERT_TRUE(wheels.has_value());
  EXPECT_FALSE(*torque);
  EXPECT_FALSE(*wheels);
}

// The DCM alone keeps the base from driving on three wheels, and only over the wheels its layout
// has: a layout without one of the four the robot description names must not start at all.
TEST(DcmComponent, RefusesABusLayoutWithoutOneOfTheDescriptionsWheels) {
  const std::string layout_file = find_params_file("robot_bus.yaml", "bus_file");
  std::ifstream in(layout_file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string rear_left =
      "  - {id: 3, model: MX-106(2.0), role: rear_left_wheel, mode: velocity, direction: 1}\n";
  ASSERT_NE(text.find(rear_left), std::string::npos);
  text.erase(text.find(rear_left), rear_left.size());
  const auto three_wheels = std::filesystem::temp_directory_path() /
                            ("mavi_three_wheels_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(three_wheels) << text;

  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  options.clock = std::make_shared<SimClock>(Time(std::chrono::seconds(10)));
  Runtime runtime(options);
  const auto& type = ComponentRegistry::instance().get("mavi::Dcm");
  auto construct = [&](const std::string& bus_file) {
    runtime.add_component(
        "mavi::Dcm", "dcm_" + std::to_string(getpid()),
        Parameters(type.description.parameters,
                   {{"bus_file", bus_file},
                    {"port", "/tmp/mavi_dcm_component_test_" + std::to_string(getpid())}},
                   "test"));
  };
  std::string error;
  try {
    construct(three_wheels.string());
  } catch (const BusLayoutError& e) {
    error = e.what();
  }
  std::filesystem::remove(three_wheels);
  EXPECT_NE(error.find(three_wheels.string()), std::string::npos) << error;
  EXPECT_NE(error.find("'rear_left_wheel'"), std::string::npos) << error;
  EXPECT_NE(error.find("mavi.urdf"), std::string::npos) << error;
  // The same runtime takes the full layout: the refusal was the missing wheel's.
  EXPECT_NO_THROW(construct(layout_file));
  runtime.stop();
}

}  // namespace
}  // namespace mavi::dcm
