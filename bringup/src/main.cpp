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
#include "mavi/cli/cli.hpp"
#include "mavi/runtime/registry.hpp"
#include "process_runner.hpp"

namespace {

using mavi::bringup::LaunchSpec;
using mavi::bringup::ProcessSpec;

constexpr int kUsageError = mavi::cli::kUsageError;

struct CommandLine {
  std::string launch_file;
  std::optional<std::string> host;
  std::optional<std::string> process;
  std::optional<int> domain;  // --domain, else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID
  std::optional<double> duration_s;
  bool stats = false;
  std::optional<std::string> describe;
  bool list = false;
};

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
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
  using mavi::cli::Interval;
  CommandLine cl;
  CLI::App app(
      "Runs the components a launch file names. No --host: every process of every host in this one "
      "process (zero-copy end to end), except processes marked `standalone`, started as child "
      "processes. --host NAME: that host's processes, each an OS process of its own (the first in "
      "this one). --process NAME: only that one. Exit codes: 0 clean stop, 2 bad command line, "
      "launch file or parameters (nothing started).",
      "mavi_bringup");
  app.add_option("launch", cl.launch_file, "the launch YAML (params/*.yaml)");
  CLI::Option* host = app.add_option("--host", cl.host, "run this host's processes only");
  app.add_option("--process", cl.process, "and of them only this one")->needs(host);
  mavi::cli::add_domain_option(app, cl.domain, "the launch file's domain");
  mavi::cli::add_number(app, "--duration", cl.duration_s, Interval::left_open(0, 1e7),
                        "stop after this long, s (default: at SIGINT/SIGTERM)");
  app.add_flag("--stats", cl.stats, "at the end, print one line per topic");
  CLI::Option* describe = app.add_option(
      "--describe", cl.describe, "print a component type's parameters and topics, and exit");
  CLI::Option* list =
      app.add_flag("--list", cl.list, "print the registered component types, and exit");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;

  // --describe and --list stand alone, as they always did (checked here rather than with CLI11's
  // excludes(), which would list every other option beside each one in the help).
  if (describe->count() + list->count() > 0) {
    for (const CLI::Option* other : app.get_options()) {
      if (other->count() > 0 && other != describe && other != list)
        return mavi::cli::usage_error(app, (cl.describe ? "--describe" : "--list") +
                                               std::string(" takes nothing else, not ") +
                                               other->get_name());
    }
    if (describe->count() > 0 && list->count() > 0)
      return mavi::cli::usage_error(app, "--describe or --list, not both");
  }
  if (cl.describe) {
    try {
      std::cout << mavi::describe_component(mavi::ComponentRegistry::instance().get(*cl.describe));
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "mavi_bringup: " << e.what() << "\n";
      return kUsageError;
    }
  }
  if (cl.list) {
    for (const auto& name : mavi::ComponentRegistry::instance().names()) std::cout << name << "\n";
    return 0;
  }
  if (cl.launch_file.empty()) return mavi::cli::usage_error(app, "no launch file given");

  LaunchSpec launch;
  try {
    launch = mavi::bringup::load_launch_file(cl.launch_file);
  } catch (const std::exception& e) {
    std::cerr << "mavi_bringup: " << e.what() << "\n";
    return kUsageError;
  }
  const int domain = cl.domain.value_or(launch.domain);

  // Which processes run here, and which as children.
  std::vector<const ProcessSpec*> here;
  std::vector<const ProcessSpec*> children;
  if (cl.host) {
    bool known_host = false;
    for (const auto& h : launch.hosts) known_host |= h == *cl.host;
    if (!known_host) {
      return mavi::cli::usage_error(app, "--host: '" + *cl.host + "' is not in " + cl.launch_file +
                                             " (hosts: " + join(launch.hosts) + ")");
    }
    for (const auto& p : launch.processes) {
      if (p.host != *cl.host || (cl.process && p.name != *cl.process)) continue;
      (here.empty() ? here : children).push_back(&p);
    }
    if (here.empty()) {
      return mavi::cli::usage_error(
          app, cl.process ? "--process: no process '" + *cl.process + "' on host '" + *cl.host + "'"
                          : "--host: host '" + *cl.host + "' runs no process");
    }
  } else {
    for (const auto& p : launch.processes) (p.standalone ? children : here).push_back(&p);
  }

  // A process of its own is named after the launch's process (a child's is "exe" otherwise, from
  // /proc/self/exe), so that top, perf and scripts/cpu_budget.sh tell them apart. Before any thread
  // starts: threads inherit the name until they set their own.
  if (cl.process) prctl(PR_SET_NAME, cl.process->substr(0, 15).c_str(), 0, 0, 0);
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
