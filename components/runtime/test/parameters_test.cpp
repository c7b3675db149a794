#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "mavi/runtime/parameter_yaml.hpp"
#include "mavi/runtime/parameters.hpp"

namespace mavi {
namespace {

ParameterSchema schema() {
  ParameterSchema s;
  s.declare("rate_hz", 10.0, {.unit = "Hz", .description = "loop rate", .min = 1, .max = 1000})
      .declare("depth", 5, {.min = 1, .max = 100})
      .declare("enabled", true)
      .declare("mode", "fast", {.choices = {"fast", "safe"}})
      .declare("gains", std::vector<double>{1.0, 2.0}, {.min = 0});
  return s;
}

std::string error_of(const std::string& yaml) {
  try {
    load_parameters(schema(), YAML::Load(yaml), "params/x.yaml");
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, DefaultsApplyWhenNothingIsGiven) {
  const Parameters p = load_parameters(schema(), YAML::Node(), "none");
  EXPECT_DOUBLE_EQ(p.get<double>("rate_hz"), 10.0);
  EXPECT_EQ(p.get<int>("depth"), 5);
  EXPECT_TRUE(p.get<bool>("enabled"));
  EXPECT_EQ(p.get<std::string>("mode"), "fast");
  EXPECT_EQ(p.get<std::vector<double>>("gains"), (std::vector<double>{1.0, 2.0}));
}

TEST(Parameters, ReadsEveryTypeFromYaml) {
  const Parameters p = load_parameters(
      schema(), YAML::Load("{rate_hz: 50, depth: 7, enabled: false, mode: safe, gains: [3, 4.5]}"),
      "x");
  EXPECT_DOUBLE_EQ(p.get<double>("rate_hz"), 50.0);  // an integer literal is a fine double
  EXPECT_EQ(p.get<int>("depth"), 7);
  EXPECT_FALSE(p.get<bool>("enabled"));
  EXPECT_EQ(p.get<std::string>("mode"), "safe");
  EXPECT_EQ(p.get<std::vector<double>>("gains"), (std::vector<double>{3.0, 4.5}));
}

TEST(Parameters, AnUnknownKeyIsAnErrorNamingFileLineKeyAndKnownKeys) {
  const std::string e = error_of("rate_hz: 10\nrate_hzz: 20\n");
  EXPECT_NE(e.find("params/x.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'rate_hzz'"), std::string::npos) << e;
  EXPECT_NE(e.find("rate_hz, depth"), std::string::npos) << e;
}

TEST(Parameters, AWrongTypeNamesKeyValueAndAllowedType) {
  const std::string e = error_of("depth: 2.5");
  EXPECT_NE(e.find("'depth'"), std::string::npos) << e;
  EXPECT_NE(e.find("'2.5'"), std::string::npos) << e;
  EXPECT_NE(e.find("int in [1, 100]"), std::string::npos) << e;
  EXPECT_NE(error_of("enabled: maybe").find("'enabled'"), std::string::npos);
  EXPECT_NE(error_of("gains: 3").find("'gains'"), std::string::npos);
}

TEST(Parameters, OutOfRangeNamesTheRangeAndUnit) {
  const std::string e = error_of("rate_hz: 5000");
  EXPECT_NE(e.find("'rate_hz' = 5000 is out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 1000] Hz"), std::string::npos) << e;
  EXPECT_NE(error_of("gains: [1, -1]").find("element"), std::string::npos);
}

TEST(Parameters, NonFiniteNumbersAreRejected) {
  EXPECT_NE(error_of("rate_hz: .nan").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("gains: [.inf]").find("not a finite number"), std::string::npos);
}

TEST(Parameters, IntegersAreDecimalAndAMissingValueIsNamed) {
  const Parameters p = load_parameters(schema(), YAML::Load("depth: 010"), "x");
  EXPECT_EQ(p.get<int>("depth"), 10) << "YAML 1.2 has no octal without 0o";
  EXPECT_NE(error_of("depth: 0x10").find("'depth'"), std::string::npos);
  EXPECT_NE(error_of("rate_hz:").find("'rate_hz' has no value"), std::string::npos)
      << error_of("rate_hz:");
}

TEST(Parameters, AChoiceOutsideTheListIsRejected) {
  const std::string e = error_of("mode: turbo");
  EXPECT_NE(e.find("one of [fast, safe]"), std::string::npos) << e;
}

TEST(Parameters, AFileThatIsNotAMapIsRejected) {
  EXPECT_NE(error_of("[1, 2]").find("must be a map"), std::string::npos);
}

TEST(Parameters, ParameterFileErrorsNameTheFile) {
  const auto path = std::filesystem::temp_directory_path() / "mavi_params_test.yaml";
  std::ofstream(path) << "depth: 1\nmode: [\n";
  try {
    load_parameter_file(schema(), path.string());
    FAIL() << "malformed YAML accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(load_parameter_file(schema(), "/nonexistent/p.yaml"), ParameterError);
}

TEST(Parameters, ReadingWithTheWrongTypeThrows) {
  const Parameters p(schema(), {}, "x");
  EXPECT_THROW(p.get<std::string>("rate_hz"), ParameterError);
  EXPECT_THROW(p.get<double>("nope"), ParameterError);
}

TEST(ParameterSchema, AnInvalidDefaultIsAProgrammingError) {
  ParameterSchema s;
  EXPECT_THROW(s.declare("x", 0.0, {.min = 1}), ParameterError);
  s.declare("y", 1);
  EXPECT_THROW(s.declare("y", 2), ParameterError);
}

}  // namespace
}  // namespace mavi
