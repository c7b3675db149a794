#include "mavi/cli/cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <sstream>

namespace mavi::cli {
namespace {

// What a tool's parse gave: the code (nothing: go on) and what it wrote.
struct Outcome {
  std::optional<int> code;
  std::string out, err;
};

Outcome run(CLI::App& app, std::vector<std::string> args) {
  args.insert(args.begin(), "tool");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  Outcome o;
  o.code = parse(app, static_cast<int>(argv.size()), argv.data(), out, err);
  o.out = out.str();
  o.err = err.str();
  return o;
}

// An environment made of a map, so that no test depends on the shell's.
Environment environment(std::map<std::string, std::string> variables) {
  return [variables = std::move(variables)](const char* name) -> const char* {
    const auto it = variables.find(name);
    return it == variables.end() ? nullptr : it->second.c_str();
  };
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(ParseNumber, ReadsTheWholeTextInDecimal) {
  EXPECT_EQ(parse_number<int>("42"), 42);
  EXPECT_EQ(parse_number<int>("-7"), -7);
  EXPECT_EQ(parse_number<int>("+5"), 5);
  EXPECT_EQ(parse_number<int>("010"), 10) << "decimal, not octal";
  EXPECT_EQ(parse_number<double>("0.25"), 0.25);
  EXPECT_EQ(parse_number<double>("-1e3"), -1000.0);
  EXPECT_EQ(parse_number<double>(".5"), 0.5);
  EXPECT_EQ(parse_number<std::uint64_t>("18446744073709551615"), UINT64_MAX);
}

TEST(ParseNumber, RefusesAnythingElse) {
  for (const char* bad : {"", " 5", "5 ", "5x", "0x10", "1.5", "+-1", "--1", "abc"})
    EXPECT_FALSE(parse_number<int>(bad)) << "'" << bad << "'";
  for (const char* bad : {"", "nan", "inf", "-inf", "1e400", "0x1p3", "1,5", "two"})
    EXPECT_FALSE(parse_number<double>(bad)) << "'" << bad << "'";
  EXPECT_FALSE(parse_number<unsigned>("-1")) << "no wrap-around to 4294967295";
  EXPECT_FALSE(parse_number<std::uint8_t>("256"));
  EXPECT_FALSE(parse_number<std::uint64_t>("18446744073709551616"));
}

TEST(Interval, ContainsItsValuesAndNamesItself) {
  EXPECT_TRUE(Interval::closed(0, 232).contains(0));
  EXPECT_TRUE(Interval::closed(0, 232).contains(232));
  EXPECT_FALSE(Interval::closed(0, 232).contains(233));
  EXPECT_FALSE(Interval::left_open(0, 3600).contains(0));
  EXPECT_TRUE(Interval::left_open(0, 3600).contains(3600));
  EXPECT_FALSE(Interval::right_open(0, 5).contains(5));
  EXPECT_FALSE(Interval::open(0, 1).contains(1));
  EXPECT_TRUE(Interval::at_least(0).contains(0));
  EXPECT_FALSE(Interval::above(0).contains(0));
  EXPECT_TRUE(Interval::any().contains(-1e300));
  EXPECT_FALSE(Interval::any().contains(std::nan(""))) << "NaN is in no interval";
  EXPECT_FALSE(Interval::at_least(0).contains(INFINITY));

  EXPECT_EQ(Interval::closed(0, 232).str(), "[0, 232]");
  EXPECT_EQ(Interval::left_open(0, 0.5).str(), "(0, 0.5]");
  EXPECT_EQ(Interval::right_open(0, 5).str(), "[0, 5)");
  EXPECT_EQ(Interval::open(0, 179).str(), "(0, 179)");
  EXPECT_EQ(Interval::at_least(0).str(), ">= 0");
  EXPECT_EQ(Interval::above(0).str(), "> 0");
  EXPECT_EQ(Interval::any().str(), "");
  EXPECT_EQ(Interval::closed(0, 1e6).str(), "[0, 1000000]");
  EXPECT_EQ(Interval::closed(-0.25, 1e-3).str(), "[-0.25, 0.001]");
}

TEST(OneLine, JoinsLinesAndDropsTrailingBlanks) {
  EXPECT_EQ(one_line("a\nb"), "a; b");
  EXPECT_EQ(one_line("a  \n\n   b\r\n"), "a; b");
  EXPECT_EQ(one_line("single"), "single");
}

TEST(Parse, HelpPrintsTheUsageAndExitsZero) {
  CLI::App app("Does a thing.", "tool");
  double seconds = 2;
  add_number(app, "--seconds", seconds, Interval::left_open(0, 3600), "how long, s");
  const Outcome o = run(app, {"--help"});
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.out.find("Does a thing."), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("--seconds FLOAT:(0, 3600]=2"), std::string::npos) << o.out;
  EXPECT_EQ(o.err, "");
}

TEST(Parse, AGoodCommandLineGoesOn) {
  CLI::App app("", "tool");
  double seconds = 2;
  int count = 1;
  add_number(app, "--seconds", seconds, Interval::left_open(0, 3600), "");
  add_number(app, "--count", count, Interval::closed(1, 10), "");
  const Outcome o = run(app, {"--seconds", "0.5", "--count=010"});
  EXPECT_EQ(o.code, std::nullopt);
  EXPECT_EQ(seconds, 0.5);
  EXPECT_EQ(count, 10);
  EXPECT_EQ(o.err, "");
}

TEST(Parse, AnOptionNotGivenKeepsItsDefault) {
  CLI::App app("", "tool");
  double seconds = 2;
  std::optional<double> limit;
  add_number(app, "--seconds", seconds, Interval::any(), "");
  add_number(app, "--limit", limit, Interval::any(), "");
  EXPECT_EQ(run(app, {}).code, std::nullopt);
  EXPECT_EQ(seconds, 2);
  EXPECT_EQ(limit, std::nullopt);
  CLI::App again("", "tool");
  add_number(again, "--limit", limit, Interval::any(), "");
  EXPECT_EQ(run(again, {"--limit", "-3"}).code, std::nullopt) << "a negative number is a value";
  EXPECT_EQ(limit, -3.0);
}

// Each bad command line: exit 2 and one line on stderr naming the argument (and what it allows).
TEST(Parse, BadArgumentsExitTwoWithOneLineNamingThem) {
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> said;
  };
  const std::vector<Case> cases = {
      {{"--no-such-option"}, {"--no-such-option"}},
      {{"--seconds"}, {"--seconds", "missing"}},
      {{"--seconds", "0"}, {"--seconds", "'0'", "a number in (0, 3600]"}},
      {{"--seconds", "nan"}, {"--seconds", "'nan'", "(0, 3600]"}},
      {{"--seconds", "fast"}, {"--seconds", "'fast'", "a number in (0, 3600]"}},
      {{"--count", "1.5"}, {"--count", "an integer in [1, 10]"}},
      {{"--count", "11"}, {"--count", "'11'", "[1, 10]"}},
      {{"--seed", "-1"}, {"--seed", "a non-negative integer"}},
      {{"--count", "2", "--count", "3"}, {"--count"}},
      {{"stray"}, {"stray"}},
  };
  for (const Case& c : cases) {
    CLI::App app("", "tool");
    double seconds = 2;
    int count = 1;
    std::uint64_t seed = 1;
    add_number(app, "--seconds", seconds, Interval::left_open(0, 3600), "");
    add_number(app, "--count", count, Interval::closed(1, 10), "");
    add_number(app, "--seed", seed, Interval::any(), "");
    const Outcome o = run(app, c.args);
    const std::string what = c.args.front();
    EXPECT_EQ(o.code, kUsageError) << what;
    EXPECT_EQ(lines(o.err), 1u) << o.err;
    EXPECT_EQ(o.err.rfind("tool: ", 0), 0u) << o.err;
    for (const std::string& s : c.said) EXPECT_NE(o.err.find(s), std::string::npos) << o.err;
    EXPECT_EQ(o.out, "");
  }
}

TEST(Parse, AnUnknownOptionIsNamedBeforeAMissingArgument) {
  CLI::App app("", "tool");
  double x = 0;
  add_number(app, "x", x, Interval::any(), "")->required();
  const Outcome o = run(app, {"--no-such-option"});
  EXPECT_EQ(o.code, kUsageError);
  EXPECT_NE(o.err.find("not expected: --no-such-option"), std::string::npos) << o.err;
  EXPECT_EQ(lines(o.err), 1u) << o.err;
}

TEST(Parse, AUsageErrorAfterParsingIsOneLineToo) {
  CLI::App app("", "tool");
  std::ostringstream err;
  EXPECT_EQ(usage_error(app, "give either angles\nor --trace", err), kUsageError);
  EXPECT_EQ(err.str(), "tool: give either angles; or --trace; see tool --help\n");
}

TEST(AddNumbers, TakesRepeatedValuesEachChecked) {
  CLI::App app("", "tool");
  std::vector<int> ids;
  add_numbers(app, "--remove", ids, Interval::closed(0, 252), "");
  EXPECT_EQ(run(app, {"--remove", "3", "--remove", "5", "7"}).code, std::nullopt);
  EXPECT_EQ(ids, (std::vector<int>{3, 5, 7}));
  CLI::App bad("", "tool");
  add_numbers(bad, "--remove", ids, Interval::closed(0, 252), "");
  const Outcome o = run(bad, {"--remove", "3", "--remove", "300"});
  EXPECT_EQ(o.code, kUsageError);
  EXPECT_NE(o.err.find("--remove: '300' is not an integer in [0, 252]"), std::string::npos)
      << o.err;
}

TEST(AddNumber, APositionalTakesNegativeNumbers) {
  CLI::App app("", "tool");
  double x = 0, y = 0;
  add_number(app, "x", x, Interval::any(), "")->required();
  add_number(app, "y", y, Interval::any(), "")->required();
  EXPECT_EQ(run(app, {"-1.5", "-2"}).code, std::nullopt);
  EXPECT_EQ(x, -1.5);
  EXPECT_EQ(y, -2);
}

// --- The domain: --domain, then MAVI_DOMAIN_ID, then ROS_DOMAIN_ID, then the tool's default. ---

TEST(DomainFromEnvironment, MaviBeforeRosAndEmptyMeansUnset) {
  EXPECT_EQ(domain_from_environment(environment({})), std::nullopt);
  EXPECT_EQ(domain_from_environment(environment({{"ROS_DOMAIN_ID", "4"}})), 4);
  EXPECT_EQ(domain_from_environment(environment({{"MAVI_DOMAIN_ID", "7"}, {"ROS_DOMAIN_ID", "4"}})),
            7);
  EXPECT_EQ(domain_from_environment(environment({{"MAVI_DOMAIN_ID", ""}, {"ROS_DOMAIN_ID", "4"}})),
            4);
  EXPECT_EQ(domain_from_environment(environment({{"MAVI_DOMAIN_ID", "232"}})), 232);
}

TEST(DomainFromEnvironment, ABadValueNamesTheVariable) {
  for (const char* bad : {"abc", "-1", "233", "1.5", " 3"}) {
    try {
      domain_from_environment(environment({{"MAVI_DOMAIN_ID", bad}}));
      ADD_FAILURE() << bad << " was taken";
    } catch (const CLI::ValidationError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("MAVI_DOMAIN_ID = '") + bad + "'"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("[0, 232]"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(domain_from_environment(environment({{"ROS_DOMAIN_ID", "x"}})),
               CLI::ValidationError);
  EXPECT_EQ(domain_from_environment(environment({{"MAVI_DOMAIN_ID", "3"}, {"ROS_DOMAIN_ID", "x"}})),
            3)
      << "only the variable in force is read";
  EXPECT_THROW(domain_from_environment(environment({{"MAVI_DOMAIN_ID", "232"}}), 231),
               CLI::ValidationError);
}

struct DomainCase {
  std::vector<std::string> args;
  std::map<std::string, std::string> variables;
  int expected;
};

TEST(DomainOption, ResolvesInOrder) {
  const std::vector<DomainCase> cases = {
      {{}, {}, 0},
      {{}, {{"ROS_DOMAIN_ID", "4"}}, 4},
      {{}, {{"MAVI_DOMAIN_ID", "7"}, {"ROS_DOMAIN_ID", "4"}}, 7},
      {{"--domain", "9"}, {{"MAVI_DOMAIN_ID", "7"}, {"ROS_DOMAIN_ID", "4"}}, 9},
      {{"--domain", "9"}, {{"MAVI_DOMAIN_ID", "bad"}}, 9},
  };
  for (const DomainCase& c : cases) {
    CLI::App app("", "tool");
    int domain = 0;
    add_domain_option(app, domain, kMaxDomain, environment(c.variables));
    EXPECT_EQ(run(app, c.args).code, std::nullopt);
    EXPECT_EQ(domain, c.expected);
  }
}

TEST(DomainOption, KeepsTheToolsDefaultAndItsMaximum) {
  CLI::App app("", "tool");
  int domain = 231;
  add_domain_option(app, domain, 231, environment({}));
  EXPECT_EQ(run(app, {}).code, std::nullopt);
  EXPECT_EQ(domain, 231);
  CLI::App high("", "tool");
  add_domain_option(high, domain, 231, environment({}));
  const Outcome o = run(high, {"--domain", "232"});
  EXPECT_EQ(o.code, kUsageError);
  EXPECT_NE(o.err.find("--domain: '232' is not an integer in [0, 231]"), std::string::npos)
      << o.err;
}

TEST(DomainOption, ABadVariableIsAUsageErrorNamingIt) {
  CLI::App app("", "tool");
  int domain = 0;
  add_domain_option(app, domain, kMaxDomain, environment({{"ROS_DOMAIN_ID", "300"}}));
  const Outcome o = run(app, {});
  EXPECT_EQ(o.code, kUsageError);
  EXPECT_EQ(lines(o.err), 1u) << o.err;
  EXPECT_NE(o.err.find("ROS_DOMAIN_ID = '300'"), std::string::npos) << o.err;
}

TEST(DomainOption, HelpDoesNotReadTheEnvironment) {
  CLI::App app("", "tool");
  int domain = 0;
  add_domain_option(app, domain, kMaxDomain, environment({{"MAVI_DOMAIN_ID", "bad"}}));
  const Outcome o = run(app, {"--help"});
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.out.find("MAVI_DOMAIN_ID"), std::string::npos) << o.out;
}

TEST(DomainOption, WithALaterFallbackStaysEmptyWhenNothingNamesOne) {
  std::optional<int> domain;
  {
    CLI::App app("", "tool");
    add_domain_option(app, domain, "the launch file's domain", kMaxDomain, environment({}));
    EXPECT_EQ(run(app, {}).code, std::nullopt);
    EXPECT_EQ(domain, std::nullopt);
  }
  {
    CLI::App app("", "tool");
    add_domain_option(app, domain, "the launch file's domain", kMaxDomain,
                      environment({{"ROS_DOMAIN_ID", "5"}}));
    EXPECT_EQ(run(app, {}).code, std::nullopt);
    EXPECT_EQ(domain, 5);
  }
  {
    CLI::App app("", "tool");
    add_domain_option(app, domain, "the launch file's domain", kMaxDomain,
                      environment({{"ROS_DOMAIN_ID", "5"}}));
    EXPECT_EQ(run(app, {"--domain", "12"}).code, std::nullopt);
    EXPECT_EQ(domain, 12);
    EXPECT_EQ(run(app, {"--domain", "x"}).code, kUsageError);
  }
}

TEST(DomainOption, ReadsTheProcessEnvironmentByDefault) {
  ASSERT_EQ(setenv("MAVI_DOMAIN_ID", "17", 1), 0);
  CLI::App app("", "tool");
  int domain = 0;
  add_domain_option(app, domain);
  const Outcome o = run(app, {});
  unsetenv("MAVI_DOMAIN_ID");
  EXPECT_EQ(o.code, std::nullopt);
  EXPECT_EQ(domain, 17);
}

}  // namespace
}  // namespace mavi::cli
