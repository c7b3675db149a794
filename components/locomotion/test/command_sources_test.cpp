#include "mavi/locomotion/command_sources.hpp"

#include <gtest/gtest.h>

namespace mavi::locomotion {
namespace {

// The message of the error `text` gives, or "" if it gives none.
std::string error_of(const std::string& text) {
  try {
    parse_command_sources(text, "sources.yaml");
  } catch (const CommandSourcesError& e) {
    return e.what();
  }
  return "";
}

TEST(CommandSources, TheProjectsFileHoldsTodaysSources) {
  const CommandSources s = load_command_sources(MAVI_COMMAND_SOURCES);
  ASSERT_EQ(s.sources.size(), 3u);
  EXPECT_EQ(s.sources[0].name, "safety");
  EXPECT_EQ(s.sources[0].priority, 100);
  EXPECT_DOUBLE_EQ(s.sources[0].timeout_s, 0.2);
  EXPECT_EQ(s.sources[1].name, "teleop");
  EXPECT_EQ(s.sources[2].name, "navigation");
  EXPECT_DOUBLE_EQ(s.find("navigation")->timeout_s, 0.5);
  EXPECT_EQ(s.find("joystick"), nullptr);
  EXPECT_EQ(s.default_source, "teleop");
  CommandMux mux(s.sources);  // and the mux takes them as they are
  mux.submit("teleop", {0.1, 0, 0}, 0.0);
  EXPECT_EQ(mux.active(0.1)->source, "teleop");
}

TEST(CommandSources, BadFilesAreErrorsNamingTheFileLineAndKey) {
  const std::string good_source = "  - {name: teleop, priority: 50, timeout_s: 0.2}\n";
  EXPECT_EQ(error_of("default_source: teleop\nsources:\n" + good_source), "");
  EXPECT_EQ(error_of("default_source: teleop\nsources:\n" + good_source + "speed: 3\n"),
            "sources.yaml:4: unknown key 'speed' in the command sources (allowed: default_source, "
            "sources)");
  EXPECT_EQ(error_of("default_source: safety\nsources:\n" + good_source),
            "sources.yaml:1: default_source 'safety' is not one of the sources");
  EXPECT_EQ(error_of("default_source: teleop\nsources:\n" + good_source + good_source),
            "sources.yaml:4: source 'teleop' twice");
  EXPECT_EQ(error_of("default_source: teleop\nsources:\n  - {name: teleop, priority: 50}\n"),
            "sources.yaml:3: a source has no 'timeout_s'");
  EXPECT_EQ(
      error_of(
          "default_source: teleop\nsources:\n  - {name: teleop, priority: 50, timeout_s: 0}\n"),
      "sources.yaml:3: timeout_s of 'teleop' = 0.000000 (allowed: 0.01 to 10 s)");
  EXPECT_EQ(
      error_of("default_source: teleop\nsources:\n  - {name: teleop, priority: high, timeout_s: "
               "0.2}\n"),
      "sources.yaml:3: 'priority' is not an integer");
  EXPECT_NE(error_of("default_source: a/b\nsources:\n  - {name: a/b, priority: 1, timeout_s: 1}\n")
                .find("not a topic name segment"),
            std::string::npos);
  EXPECT_EQ(error_of("default_source: teleop\nsources: []\n"),
            "sources.yaml:2: 'sources' must be a list of at least one {name, priority, timeout_s}");
  EXPECT_NE(error_of("sources: [\n").find("sources.yaml:"), std::string::npos)
      << "a YAML syntax error names the file and line";
  EXPECT_THROW(load_command_sources("/no/such/sources.yaml"), CommandSourcesError);
}

}  // namespace
}  // namespace mavi::locomotion
