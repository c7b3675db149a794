// mavi_bringup: runs the components a launch file names.
//
//   mavi_bringup <launch.yaml> [--host NAME] [--process NAME] [--domain N] [--duration S] [--stats]
//   mavi_bringup --describe <type>
//   mavi_bringup --list
//
// No --host: every process of every host runs in this one process (zero-copy end to end), except
// processes marked `standalone`, which are started as child processes. --host NAME: that host's
// processes, each an OS process of its own (the first in this one). --process NAME: only that one.
// Exit codes: 0 clean stop, 2 bad command line / launch file / parameters (nothing started).
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "launch_file.hpp"
#include "mavi/runtime/registry.hpp"
#include "process_runner.hpp"

namespace {

using mavi::bringup::LaunchSpec;
using mavi::bringup::ProcessSpec;

constexpr int kUsageError = 2;

struct CommandLine {
  std::string launch_file;
  std::optional<std::string> host;
  std::optional<std::string> process;
  std::optional<int> domain;
  std::optional<double> duration_s;
  bool stats = false;
};

const char* const kUsage =
    "usage: mavi_bringup <launch.yaml> [--host NAME] [--process NAME] [--domain N] [--duration S] "
    "[--stats]\n"
    "       mavi_bringup --describe <type>\n"
    "       mavi_bringup --list\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "mavi_bringup: " << message << "\n" << kUsage;
  std::exit(kUsageError);
}

int parse_domain(const std::string& text, const std::string& where) {
  try {
    std::size_t used = 0;
    const int d = std::stoi(text, &used);
    if (used == text.size() && d >= 0 && d <= 232) return d;
  } catch (const std::exception&) {
  }
  usage_error(where + " = '" + text + "' is not a DDS domain id in [0, 232]");
}

CommandLine parse(int argc, char** argv) {
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) usage_error(arg + " needs " + what);
      return argv[++i];
    };
    if (arg == "--host") {
      cl.host = value("a host name");
    } else if (arg == "--process") {
      cl.process = value("a process name");
    } else if (arg == "--domain") {
      cl.domain = parse_domain(value("a domain id"), "--domain");
    } else if (arg == "--duration") {
      const std::string text = value("seconds");
      try {
        std::size_t used = 0;
        cl.duration_s = std::stod(text, &used);
        if (used != text.size() || !(*cl.duration_s > 0) || *cl.duration_s > 1e7)
          throw std::exception();
      } catch (const std::exception&) {
        usage_error("--duration = '" + text + "' is not a positive number of seconds");
      }
    } else if (arg == "--stats") {
      cl.stats = true;
    } else if (!arg.empty() && arg[0] == '-') {
      usage_error("unknown option '" + arg + "'");
    } else if (cl.launch_file.empty()) {
      cl.launch_file = arg;
    } else {
      usage_error("more than one launch file given");
    }
  }
  if (cl.launch_file.empty()) usage_error("no launch file given");
  return cl;
}

// Starts `mavi_bringup <launch> --host H --process P ...` as a child process.
pid_t spawn_child(const CommandLine& cl, int domain, const ProcessSpec& p) {
  std::vector<std::string> args = {"/proc/self/exe", cl.launch_file,        "--host",
                                   p.host,           "--process",           p.name,
                                   "--domain",       std::to_string(domain)};
  if (cl.duration_s) args.insert(args.end(), {"--duration", std::to_string(*cl.duration_s)});
  if (cl.stats) args.push_back("--stats");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // A child must not outlive its parent (killed with SIGKILL, say): half a robot left running.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    execv(argv[0], argv.data());
    std::perror("mavi_bringup: exec");
    _exit(127);
  }
  return pid;
}

int wait_children(const std::vector<pid_t>& children) {
  int worst = 0;
  for (pid_t child : children) {
    int status = 0;
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code != 0) worst = code;
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--describe") {
    try {
      std::cout << mavi::describe_component(mavi::ComponentRegistry::instance().get(argv[2]));
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "mavi_bringup: " << e.what() << "\n";
      return kUsageError;
    }
  }
  if (argc == 2 && std::string(argv[1]) == "--list") {
    for (const auto& name : mavi::ComponentRegistry::instance().names()) std::cout << name << "\n";
    return 0;
  }
  const CommandLine cl = parse(argc, argv);

  LaunchSpec launch;
  try {
    launch = mavi::bringup::load_launch_file(cl.launch_file);
  } catch (const std::exception& e) {
    std::cerr << "mavi_bringup: " << e.what() << "\n";
    return kUsageError;
  }

  int domain = launch.domain;
  if (cl.domain) {
    domain = *cl.domain;
  } else if (const char* env = std::getenv("MAVI_DOMAIN_ID"); env && *env) {
    domain = parse_domain(env, "MAVI_DOMAIN_ID");
  }

  // Which processes run here, and which as children.
  std::vector<const ProcessSpec*> here;
  std::vector<const ProcessSpec*> children;
  if (cl.host) {
    bool known_host = false;
    for (const auto& h : launch.hosts) known_host |= h == *cl.host;
    if (!known_host) {
      std::string hosts;
      for (const auto& h : launch.hosts) hosts += (hosts.empty() ? "" : ", ") + h;
      usage_error("host '" + *cl.host + "' is not in " + cl.launch_file + " (hosts: " + hosts +
                  ")");
    }
    for (const auto& p : launch.processes) {
      if (p.host != *cl.host || (cl.process && p.name != *cl.process)) continue;
      (here.empty() ? here : children).push_back(&p);
    }
    if (here.empty())
      usage_error("no process '" + cl.process.value_or("") + "' on host '" + *cl.host + "'");
  } else {
    if (cl.process) usage_error("--process needs --host");
    for (const auto& p : launch.processes) (p.standalone ? children : here).push_back(&p);
  }

  mavi::bringup::block_stop_signals();  // before any thread: children and threads inherit it
  std::vector<pid_t> pids;
  for (const ProcessSpec* p : children) {
    const pid_t pid = spawn_child(cl, domain, *p);
    if (pid < 0) {
      std::perror("mavi_bringup: fork");
      for (pid_t started : pids) kill(started, SIGTERM);
      wait_children(pids);
      return 1;
    }
    pids.push_back(pid);
  }

  mavi::bringup::RunOptions options;
  options.domain = domain;
  options.duration_s = cl.duration_s;
  options.stats = cl.stats;
  options.process_label =
      here.empty() ? "bringup" : (cl.host ? here.front()->name : std::string("all"));
  int code = 0;
  if (here.empty()) {
    mavi::bringup::wait_for_stop(cl.duration_s, pids);  // only standalone processes: supervise
  } else {
    try {
      code = mavi::bringup::run_processes(launch, here, options, pids);
    } catch (const std::exception& e) {
      std::cerr << "mavi_bringup: " << e.what() << "\n";
      code = 1;
    }
  }
  for (pid_t pid : pids) kill(pid, SIGTERM);
  const int child_code = wait_children(pids);
  return code != 0 ? code : child_code;
}
