// Starts real mavi_bringup processes (a talker on host "robot", a listener on host "client") on a
// DDS domain of its own and checks what crosses between them: delivery, order, no duplicates, the
// effect of the history depth, transient-local for late joiners; and the bringup's command line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mavi/runtime/testing/test_domain.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct Child {
  pid_t pid = -1;
  int out_fd = -1;  // stdout and stderr together
};

Child start(const std::vector<std::string>& args) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe");
  std::vector<std::string> all = {MAVI_BRINGUP_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  return {pid, fds[0]};
}

struct Result {
  int exit_code = -1;
  std::string output;
};

Result finish(Child c) {
  Result r;
  char buffer[4096];
  ssize_t n;
  while ((n = read(c.out_fd, buffer, sizeof buffer)) > 0)
    r.output.append(buffer, static_cast<std::size_t>(n));
  close(c.out_fd);
  int status = 0;
  waitpid(c.pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

Result run(const std::vector<std::string>& args) { return finish(start(args)); }

// The Listener's closing line, as a map: received, first, last, duplicates, out_of_order, gaps.
std::map<std::string, long long> listener_summary(const std::string& output,
                                                  const std::string& name) {
  std::map<std::string, long long> out;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("listener=" + name + " ", 0) != 0) continue;
    std::istringstream fields(line);
    std::string field;
    while (fields >> field) {
      const auto eq = field.find('=');
      if (eq != std::string::npos && field.substr(0, eq) != "listener") {
        out[field.substr(0, eq)] = std::stoll(field.substr(eq + 1));
      }
    }
  }
  return out;
}

class MultiProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = mavi::testing::claim_test_domain();
    dir_ = fs::temp_directory_path() /
           ("mavi_mp_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string launch(const std::string& talker_params, const std::string& listener_params,
                     const std::string& header = "") {
    const fs::path path = dir_ / "launch.yaml";
    std::ofstream(path) << header
                        << "hosts:\n"
                           "  robot:\n    processes:\n      robot_main:\n        components:\n"
                           "          - {type: mavi::Talker, name: talker, parameters: {"
                        << talker_params
                        << "}}\n"
                           "  client:\n    processes:\n      client_main:\n        components:\n"
                           "          - {type: mavi::Listener, name: listener, parameters: {"
                        << listener_params << "}}\n";
    return path.string();
  }
  std::vector<std::string> host(const std::string& file, const std::string& h, double seconds) {
    return {file,
            "--host",
            h,
            "--domain",
            std::to_string(domain_),
            "--duration",
            std::to_string(seconds),
            "--stats"};
  }

  // The listener (host client) first, then, `gap` later, the talker (host robot) until it ends.
  struct Pair {
    Result talker, listener;
  };
  Pair listener_then_talker(const std::string& file, double listener_s, double talker_s,
                            std::chrono::milliseconds gap = 500ms) {
    Child listener = start(host(file, "client", listener_s));
    std::this_thread::sleep_for(gap);
    Pair pair;
    pair.talker = run(host(file, "robot", talker_s));
    pair.listener = finish(listener);
    return pair;
  }

  int domain_ = 0;
  fs::path dir_;
};

TEST_F(MultiProcess, DeliversInOrderWithoutLossOrDuplicatesOnceMatched) {
  const std::string file =
      launch("rate_hz: 100, depth: 100, log_every: 0", "depth: 100, log_every: 0");
  const auto [talker, l] = listener_then_talker(file, 4.0, 2.5, 500ms);
  ASSERT_EQ(talker.exit_code, 0) << talker.output;
  ASSERT_EQ(l.exit_code, 0) << l.output;
  const auto s = listener_summary(l.output, "listener");
  ASSERT_FALSE(s.empty()) << l.output;
  EXPECT_GT(s.at("received"), 100) << l.output;  // of ~250: discovery may take up to a second
  EXPECT_EQ(s.at("duplicates"), 0);
  EXPECT_EQ(s.at("out_of_order"), 0);
  EXPECT_EQ(s.at("gaps"), 0) << "reliable, depth 100, fast listener: nothing may be lost";
  EXPECT_EQ(s.at("received"), s.at("last") - s.at("first") + 1);
  // The talker's --stats line, and the listener's, count the same topic.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      talker.output, m,
      std::regex(
          R"(topic=chatter type=std_msgs/msg/String published=(\d+) received=0 hz=([\d.]+))")))
      << talker.output;
  EXPECT_EQ(std::stoll(m[1]), s.at("last"));
  EXPECT_NEAR(std::stod(m[2]), 100.0, 15.0);
  ASSERT_TRUE(std::regex_search(
      l.output, m,
      std::regex(R"(topic=chatter type=std_msgs/msg/String published=0 received=(\d+))")));
  EXPECT_EQ(std::stoll(m[1]), s.at("received"));
}

TEST_F(MultiProcess, ASlowSubscriberWithDepthOneGetsTheNewestAndDropsTheRest) {
  const std::string file =
      launch("rate_hz: 200, depth: 1, log_every: 0", "depth: 1, work_s: 0.05, log_every: 0");
  const auto [talker, l] = listener_then_talker(file, 4.0, 2.5, 500ms);
  ASSERT_EQ(talker.exit_code, 0) << talker.output;
  const auto s = listener_summary(l.output, "listener");
  ASSERT_FALSE(s.empty()) << l.output;
  // ~400 published, 20 per second handled: most are dropped, none repeated or reordered.
  EXPECT_LT(s.at("received"), 120);
  EXPECT_GT(s.at("received"), 10);
  EXPECT_GT(s.at("gaps"), 100);
  EXPECT_EQ(s.at("duplicates"), 0);
  EXPECT_EQ(s.at("out_of_order"), 0);
}

TEST_F(MultiProcess, TransientLocalGivesALateListenerTheLastDepthMessages) {
  const std::string file = launch("rate_hz: 100, count: 20, depth: 5, durability: transient_local",
                                  "depth: 5, durability: transient_local");
  Child talker = start(host(file, "robot", 5.0));
  std::this_thread::sleep_for(1500ms);  // all 20 published before the listener exists
  const Result l = run(host(file, "client", 3.0));
  finish(talker);
  const auto s = listener_summary(l.output, "listener");
  ASSERT_FALSE(s.empty()) << l.output;
  EXPECT_EQ(s.at("received"), 5) << l.output;
  EXPECT_EQ(s.at("first"), 16);
  EXPECT_EQ(s.at("last"), 20);
}

TEST_F(MultiProcess, AVolatileLateListenerGetsNothingOld) {
  const std::string file =
      launch("rate_hz: 100, count: 20, depth: 5, durability: transient_local", "depth: 5");
  Child talker = start(host(file, "robot", 3.0));
  std::this_thread::sleep_for(1500ms);
  const Result l = run(host(file, "client", 1.0));
  finish(talker);
  const auto s = listener_summary(l.output, "listener");
  ASSERT_FALSE(s.empty()) << l.output;
  EXPECT_EQ(s.at("received"), 0) << l.output;
}

// The two hosts find each other through a Fast DDS discovery server (as over a WiFi that drops
// multicast): clients of a server do not use multicast discovery at all.
TEST_F(MultiProcess, DiscoversThroughADiscoveryServer) {
  // Offset 200 of a domain's block of 250 ports is no DDS well-known port of any domain.
  const int port = 7400 + 250 * domain_ + 200;
  const pid_t server = fork();
  if (server == 0) {
    execl("/usr/bin/fast-discovery-server", "fast-discovery-server", "-i", "0", "-l", "127.0.0.1",
          "-p", std::to_string(port).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(500ms);
  const std::string file =
      launch("rate_hz: 50, depth: 100, log_every: 0", "depth: 100, log_every: 0",
             "discovery: {mode: server, server: 127.0.0.1:" + std::to_string(port) + "}\n");
  const auto [talker, l] = listener_then_talker(file, 4.0, 3.0, 300ms);
  kill(server, SIGTERM);
  waitpid(server, nullptr, 0);
  ASSERT_EQ(talker.exit_code, 0) << talker.output;
  const auto s = listener_summary(l.output, "listener");
  ASSERT_FALSE(s.empty()) << l.output;
  EXPECT_GT(s.at("received"), 50) << l.output;
  EXPECT_EQ(s.at("duplicates"), 0);
  EXPECT_EQ(s.at("gaps"), 0);
}

TEST_F(MultiProcess, DiscoversThroughAStaticPeerList) {
  const std::string file =
      launch("rate_hz: 50, depth: 100, log_every: 0", "depth: 100, log_every: 0",
             "discovery: {mode: static_peers, peers: [127.0.0.1]}\n");
  const auto [talker, l] = listener_then_talker(file, 3.5, 2.5, 300ms);
  ASSERT_EQ(talker.exit_code, 0) << talker.output;
  const auto s = listener_summary(l.output, "listener");
  ASSERT_FALSE(s.empty()) << l.output;
  EXPECT_GT(s.at("received"), 50) << l.output;
}

TEST_F(MultiProcess, AllInOneRunsStandaloneProcessesAsChildren) {
  const fs::path path = dir_ / "all.yaml";
  std::ofstream(path)
      << "hosts:\n"
         "  robot:\n    processes:\n      robot_main:\n        components:\n"
         "          - {type: mavi::Talker, name: talker, parameters: {rate_hz: 50, topic: t}}\n"
         "          - {type: mavi::Listener, name: near, parameters: {topic: t, log_every: 0}}\n"
         "  client:\n    processes:\n      client_main:\n        standalone: true\n        "
         "components:\n"
         "          - {type: mavi::Listener, name: far, parameters: {topic: t, log_every: 0}}\n";
  const Result r = run({path.string(), "--domain", std::to_string(domain_), "--duration", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto near = listener_summary(r.output, "near");
  const auto far = listener_summary(r.output, "far");
  ASSERT_FALSE(near.empty()) << r.output;
  ASSERT_FALSE(far.empty()) << r.output;
  EXPECT_GT(near.at("received"), 100);
  EXPECT_GT(far.at("received"), 50) << "the standalone child hears the talker over DDS";
  EXPECT_EQ(near.at("duplicates") + far.at("duplicates"), 0);
}

TEST_F(MultiProcess, StopsCleanlyOnSigterm) {
  const std::string file = launch("rate_hz: 10", "");
  Child c = start({file, "--domain", std::to_string(domain_)});
  std::this_thread::sleep_for(1500ms);
  kill(c.pid, SIGTERM);
  const Result r = finish(c);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("listener=listener "), std::string::npos) << "on_stop ran";
}

// --- Command line and launch-file errors: exit code 2, one clear message, nothing started. ---

class BringupErrors : public MultiProcess {
 protected:
  Result run_yaml(const std::string& yaml) {
    const fs::path path = dir_ / "bad.yaml";
    std::ofstream(path) << yaml;
    return run({path.string(), "--duration", "1"});
  }
};

TEST_F(BringupErrors, ATypoInAParameterNamesFileLineKeyAndKnownKeys) {
  const Result r = run_yaml(
      "hosts:\n  robot:\n    processes:\n      p:\n        components:\n"
      "          - type: mavi::Talker\n            name: t\n            parameters:\n              "
      "rate_hzz: 5\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.yaml:9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown parameter 'rate_hzz'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rate_hz"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("publishing"), std::string::npos) << "nothing may start";
}

TEST_F(BringupErrors, AnOutOfRangeValueNamesTheRange) {
  const Result r = run_yaml(
      "hosts:\n  robot:\n    processes:\n      p:\n        components:\n"
      "          - {type: mavi::Talker, name: t, parameters: {rate_hz: -3}}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'rate_hz' = -3 is out of range"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[0.01, 10000] Hz"), std::string::npos) << r.output;
}

TEST_F(BringupErrors, AnUnknownComponentTypeListsTheKnownOnes) {
  const Result r = run_yaml(
      "hosts:\n  robot:\n    processes:\n      p:\n        components:\n"
      "          - {type: mavi::Talkr, name: t}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown component type 'mavi::Talkr'"), std::string::npos) << r.output;
  for (const char* known : {"mavi::Dcm", "mavi::Lidar", "mavi::Simulator", "mavi::Talker"}) {
    EXPECT_NE(r.output.find(known), std::string::npos) << r.output;
  }
}

TEST_F(BringupErrors, UnknownLaunchKeysAndBadYamlAreErrors) {
  Result r = run_yaml("domian: 3\nhosts: {}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown key 'domian'"), std::string::npos) << r.output;
  r = run_yaml("hosts: [\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.yaml:"), std::string::npos) << r.output;
  r = run({"/nonexistent.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("cannot open launch file"), std::string::npos) << r.output;
}

TEST_F(BringupErrors, BadDiscoverySettingsDuplicateKeysAndEmptyNamesAreLaunchErrors) {
  const std::string body =
      "hosts:\n  robot:\n    processes:\n      p:\n        components:\n"
      "          - {type: mavi::Talker, name: t}\n";
  Result r = run_yaml("discovery: {mode: static_peers, peers: [not.an.ip]}\n" + body);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'not.an.ip' is not an IPv4 address"), std::string::npos) << r.output;
  r = run_yaml("discovery: {mode: server, server: '127.0.0.1:abc'}\n" + body);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("<port 1-65535>"), std::string::npos) << r.output;
  r = run_yaml("domain: 1\ndomain: 2\n" + body);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("given twice"), std::string::npos) << r.output;
  r = run_yaml(
      "hosts:\n  robot:\n    processes:\n      p:\n        components:\n"
      "          - {type: mavi::Talker, name: ''}\n");
  EXPECT_EQ(r.exit_code, 2);
  r = run_yaml(
      "hosts:\n  robot:\n    processes:\n      p:\n        components:\n"
      "          - {type: mavi::Talker, name: t, parameters: {topic: 'bad topic'}}\n");
  EXPECT_EQ(r.exit_code, 2) << "a component that cannot be built is a configuration error";
  EXPECT_NE(r.output.find("topic name 'bad topic'"), std::string::npos) << r.output;
}

TEST_F(MultiProcess, ALaunchOfOnlyStandaloneProcessesRunsForItsDuration) {
  const fs::path path = dir_ / "standalone.yaml";
  std::ofstream(path) << "hosts:\n  robot:\n    processes:\n      only:\n        standalone: true\n"
                         "        components:\n          - {type: mavi::Talker, name: t, "
                         "parameters: {rate_hz: 10}}\n";
  const auto start_time = std::chrono::steady_clock::now();
  const Result r = run({path.string(), "--domain", std::to_string(domain_), "--duration", "2"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(seconds, 1.8);
  EXPECT_NE(r.output.find("publishing 'hello 15'"), std::string::npos) << r.output;
}

TEST_F(BringupErrors, BadCommandLinesAreUsageErrors) {
  const std::string file = launch("", "");
  EXPECT_EQ(run({file, "--host", "moon"}).exit_code, 2);
  EXPECT_EQ(run({file, "--domain", "999"}).exit_code, 2);
  EXPECT_EQ(run({file, "--duration", "-1"}).exit_code, 2);
  EXPECT_EQ(run({file, "--frobnicate"}).exit_code, 2);
}

TEST_F(BringupErrors, DescribePrintsParametersAndTopics) {
  const Result r = run({"--describe", "mavi::Talker"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("rate_hz = 2  (double in [0.01, 10000] Hz)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("publishes  <topic> [std_msgs/msg/String]"), std::string::npos)
      << r.output;
  EXPECT_EQ(run({"--describe", "mavi::Nope"}).exit_code, 2);
}

}  // namespace
