// mavi_bench_transport: one-way latency, publish to callback, for 64 B, 64 KiB, 1 MiB and 6 MiB
// payloads through the runtime in one process, the runtime between two processes, and a bare Fast
// DDS pair between two processes with Fast DDS's defaults (the floor the runtime is measured
// against). One line per case:
//   transport=<intra|inter|raw_dds> bytes=<N> p50_us=<x> p99_us=<y> samples=<n>
// Options: --only intra|inter|raw_dds, --domain N (default 231; raw_dds uses N + 1).
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "raw_dds_pair.hpp"
#include "runtime_pair.hpp"

int main(int argc, char** argv) {
  std::string only, echo;
  int domain =
      231;  // above the test domains (mavi/runtime/testing/test_domain.hpp); + 1 for raw_dds
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--only")
      only = argv[i + 1];
    else if (key == "--echo")
      echo = argv[i + 1];
    else if (key == "--domain")
      domain = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr,
                   "usage: mavi_bench_transport [--only intra|inter|raw_dds] [--domain N]\n");
      return 2;
    }
  }
  if (!echo.empty()) {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);  // before any thread: sigwait in the echo loop
    return echo == "raw_dds" ? mavi::bench::run_raw_dds_echo(domain)
                             : mavi::bench::run_runtime_echo(domain);
  }
  if (only.empty() || only == "intra") mavi::bench::run_intra();
  if (only.empty() || only == "inter") mavi::bench::run_inter(domain);
  if (only.empty() || only == "raw_dds") mavi::bench::run_raw_dds(domain + 1);
  return 0;
}
