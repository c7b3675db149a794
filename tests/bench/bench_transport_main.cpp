// mavi_bench_transport: one-way latency, publish to callback, for 64 B, 64 KiB, 1 MiB and 6 MiB
// payloads through the runtime in one process, the runtime between two processes, and a bare Fast
// DDS pair between two processes with Fast DDS's defaults (the floor the runtime is measured
// against). One line per case:
//   transport=<intra|inter|raw_dds> bytes=<N> p50_us=<x> p99_us=<y> samples=<n>
// Options: --only intra|inter|raw_dds, --domain N (else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID, else
// 231; raw_dds uses N + 1).
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "mavi/cli/cli.hpp"
#include "raw_dds_pair.hpp"
#include "runtime_pair.hpp"

int main(int argc, char** argv) {
  std::string only, echo;
  // Above the test domains (mavi/runtime/testing/test_domain.hpp); raw_dds takes the next one, so
  // the highest is one below mavi::cli::kMaxDomain.
  int domain = 231;
  CLI::App app(
      "One-way latency, publish to callback, for 64 B to 6 MiB payloads: through the runtime in "
      "one process (intra), between two processes (inter), and a bare Fast DDS pair with Fast "
      "DDS's defaults (raw_dds, on the domain after --domain).",
      "mavi_bench_transport");
  app.add_option("--only", only, "run one case only")
      ->check(CLI::IsMember({"intra", "inter", "raw_dds"}));
  mavi::cli::add_domain_option(app, domain, mavi::cli::kMaxDomain - 1);
  // The echo process this benchmark starts of itself (bench_common.hpp's spawn_self).
  app.add_option("--echo", echo, "")->group("")->check(CLI::IsMember({"runtime", "raw_dds"}));
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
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
