// What `mavi_bringup --describe` says a component publishes and subscribes is what it creates.
// Both come from the same port declarations (mavi/runtime/port.hpp); the runtime already refuses a
// component that creates an endpoint its description leaves out. This test checks the other
// direction as well, and on every component type the bringup links: each is built (not started)
// with the parameters `make run` gives it (params/sim.yaml, as sim_launch.hpp adapts it for
// tests), and every declared topic without a condition must have been created, every endpoint
// created must be declared. A type that params/sim.yaml does not run is built here with its
// defaults; a registered type this test does not build fails it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "sim_launch.hpp"

namespace {

using namespace mavi;

class DescribeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mavi_describe_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  static RuntimeOptions options() {
    RuntimeOptions o;
    o.enable_dds = false;
    o.diagnostics_period = Duration(0);
    return o;
  }

  // The mismatches of every component of `runtime`, one line each, named.
  static std::string mismatches(const Runtime& runtime, std::set<std::string>& checked) {
    std::string out;
    for (const ComponentContext* c : runtime.contexts()) {
      if (c->type().empty()) continue;  // a bare context, not a component
      checked.insert(c->type());
      const auto& description = ComponentRegistry::instance().get(c->type()).description;
      for (const std::string& m : endpoint_mismatches(description, c->endpoints(), true))
        out += "  " + c->type() + " (" + c->name() + "): " + m + "\n";
    }
    return out;
  }

  std::filesystem::path dir_;
};

TEST_F(DescribeTest, EveryComponentCreatesWhatItsDescriptionSaysAndNothingElse) {
  std::set<std::string> checked;
  {
    Runtime runtime(options());
    mavi::testing::add_sim_launch(runtime,
                                  bringup::load_launch_file(find_params_file("sim.yaml", "launch")),
                                  dir_, "describe_test");
    const std::string wrong = mismatches(runtime, checked);
    EXPECT_TRUE(wrong.empty()) << "described and created differ:\n" << wrong;
  }
  // The registered types that params/sim.yaml does not run, with their defaults.
  for (const std::string& type : ComponentRegistry::instance().names()) {
    if (checked.count(type)) continue;
    Runtime runtime(options());
    ASSERT_NO_THROW(runtime.add_component(
        type, "probe",
        Parameters(ComponentRegistry::instance().get(type).description.parameters, {},
                   "describe_test")))
        << type << " cannot be built with its defaults: give it parameters here";
    const std::string wrong = mismatches(runtime, checked);
    EXPECT_TRUE(wrong.empty()) << "described and created differ:\n" << wrong;
  }
  for (const std::string& type : ComponentRegistry::instance().names())
    EXPECT_TRUE(checked.count(type)) << type << " was not checked";
}

}  // namespace
