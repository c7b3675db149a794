#include "process_runner.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>

#include "mavi/runtime/logger.hpp"
#include "mavi/runtime/runtime.hpp"

namespace mavi::bringup {

namespace {

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGCHLD);
  return set;
}

// True if a child has exited (looked at without reaping it: the caller still waits for it).
bool a_child_exited(const std::vector<int>& children) {
  for (int pid : children) {
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        info.si_pid == pid) {
      return true;
    }
  }
  return false;
}

}  // namespace

void block_stop_signals() {
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int wait_for_stop(std::optional<double> duration_s, const std::vector<int>& children) {
  const sigset_t set = stop_signals();
  timespec start{};
  clock_gettime(CLOCK_MONOTONIC, &start);
  for (;;) {
    timespec timeout{1, 0};
    if (duration_s) {
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const double left =
          *duration_s - ((now.tv_sec - start.tv_sec) + (now.tv_nsec - start.tv_nsec) * 1e-9);
      if (left <= 0) return 0;
      const double step = std::min(left, 1.0);
      timeout.tv_sec = static_cast<time_t>(step);
      timeout.tv_nsec = static_cast<long>((step - std::floor(step)) * 1e9);
    }
    if (a_child_exited(children)) return -1;
    const int sig = sigtimedwait(&set, nullptr, &timeout);
    if (sig > 0 && sig != SIGCHLD) return sig;
  }
}

int run_processes(const LaunchSpec& launch, const std::vector<const ProcessSpec*>& processes,
                  const RunOptions& options, const std::vector<int>& children) {
  const Logger log("bringup/" + options.process_label);
  RuntimeOptions runtime_options;
  runtime_options.process_name = options.process_label;
  runtime_options.clock = make_clock(launch.clock);
  runtime_options.dds.domain_id = options.domain;
  runtime_options.dds.discovery = launch.discovery;
  runtime_options.qos_overrides = launch.qos;

  std::unique_ptr<Runtime> built;
  std::size_t count = 0;
  try {
    built = std::make_unique<Runtime>(runtime_options);
    for (const ProcessSpec* process : processes) {
      // Thread names are the launch file's, per process: "control" in two processes is two threads.
      for (const ThreadSpec& t : process->threads)
        built->executor(process->name + "/" + t.name, t.settings);
      for (const ComponentSpec& c : process->components) {
        built->add_component(c.type, c.name, c.parameters,
                             c.thread.empty() ? "" : process->name + "/" + c.thread);
        ++count;
      }
    }
  } catch (const std::exception& e) {
    log.error(str("cannot build the components, nothing started: ", e.what()));
    return 2;
  }
  Runtime& runtime = *built;
  runtime.start();
  log.info(str(
      "running ", count, " components on DDS domain ", options.domain,
      options.duration_s ? str(" for ", *options.duration_s, " s") : std::string(" until Ctrl-C")));

  const int sig = wait_for_stop(options.duration_s, children);
  if (sig > 0) log.info(str("signal ", sig, ": stopping"));
  if (sig < 0) log.error("a child process exited: stopping");
  runtime.stop();
  const auto stats = runtime.topic_stats();  // after stop: the final counts

  if (options.stats) {
    for (const TopicStats& s : stats) {
      std::printf("topic=%s type=%s published=%llu received=%llu hz=%.2f\n", s.topic.c_str(),
                  s.type.c_str(), static_cast<unsigned long long>(s.published),
                  static_cast<unsigned long long>(s.received), s.hz);
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace mavi::bringup
