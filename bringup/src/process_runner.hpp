#pragma once
// Builds the runtime of one OS process from the launch specs of the processes it hosts, runs it
// until a stop signal or the duration ends, and prints the per-topic statistics.
#include <optional>
#include <vector>

#include "launch_file.hpp"

namespace mavi::bringup {

struct RunOptions {
  int domain = 0;
  std::optional<double> duration_s;  // none: until SIGINT/SIGTERM
  bool stats = false;
  std::string process_label;  // for logs and the DDS participant name
};

// Blocks SIGINT, SIGTERM and SIGCHLD in the calling thread; call before any thread exists so that
// every thread inherits the mask and only the main thread receives them (in sigtimedwait).
void block_stop_signals();

// Waits for SIGINT/SIGTERM, the end of `duration_s`, or the exit of one of `children` (a child that
// dies takes the deployment down with it, rather than leaving half a robot running).
// Returns the signal, 0 when the duration ended, -1 when a child exited.
int wait_for_stop(std::optional<double> duration_s, const std::vector<int>& children);

// Builds and runs `processes` in this OS process until wait_for_stop() returns. Exit code: 0 after
// a clean stop, 2 if the components could not be built (a configuration error; nothing ran),
// 1 if the runtime failed after that.
int run_processes(const LaunchSpec& launch, const std::vector<const ProcessSpec*>& processes,
                  const RunOptions& options, const std::vector<int>& children);

}  // namespace mavi::bringup
