// mavi_bench_timer [SECONDS]: period jitter of a runtime timer at 100 Hz on the steady clock,
// measured by the timer itself (|actual period − 10 ms|). Prints:
//   timer_hz=100 seconds=<s> fired=<n> jitter_p50_us=<x> jitter_p99_us=<y> jitter_max_us=<z>
//   overruns=<n>
#include <cstdio>
#include <thread>

#include "mavi/cli/cli.hpp"
#include "mavi/runtime/executor.hpp"

int main(int argc, char** argv) {
  double seconds = 10;
  CLI::App app(
      "Period jitter of a runtime timer at 100 Hz on the steady clock, measured by the timer "
      "itself.",
      "mavi_bench_timer");
  mavi::cli::add_number(app, "seconds", seconds, mavi::cli::Interval::left_open(0, 86400),
                        "how long to run, s");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  mavi::Executor executor("timer100", std::make_shared<mavi::SteadyClock>());
  auto timer = executor.add_timer(std::chrono::milliseconds(10), [] {});
  executor.start();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  executor.stop();
  const mavi::TimerStats s = timer->stats();
  auto us = [](mavi::Duration d) { return std::chrono::duration<double, std::micro>(d).count(); };
  std::printf(
      "timer_hz=100 seconds=%.0f fired=%llu jitter_p50_us=%.1f jitter_p99_us=%.1f "
      "jitter_max_us=%.1f overruns=%llu\n",
      seconds, static_cast<unsigned long long>(s.fired), us(s.jitter_p50), us(s.jitter_p99),
      us(s.jitter_max), static_cast<unsigned long long>(s.overruns));
  return 0;
}
