// mavi_bench_dcm_decoder: throughput of the streaming decoder on a stream of Sync Read replies
// (status packets of 10 data bytes, as the DCM's 100 Hz cycle receives them), fed in 64-byte
// chunks as a serial port delivers them. The target is >= 50 MB/s (Google Benchmark prints the
// rate as bytes_per_second).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "mavi/cli/cli.hpp"
#include "mavi/dcm/decoder.hpp"

namespace {

std::vector<std::uint8_t> status_stream(std::size_t bytes) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> stream;
  while (stream.size() < bytes) {
    std::vector<std::uint8_t> data(10);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    mavi::dcm::encode_into(
        mavi::dcm::make_status(static_cast<std::uint8_t>(1 + rng() % 20), 0, data), stream);
  }
  return stream;
}

void BM_DecodeStatusStream(benchmark::State& state) {
  const auto stream = status_stream(1 << 20);
  std::size_t packets = 0;
  for (auto _ : state) {
    mavi::dcm::PacketDecoder decoder;
    for (std::size_t i = 0; i < stream.size(); i += 64) {
      decoder.feed(std::span(stream.data() + i, std::min<std::size_t>(64, stream.size() - i)));
      while (auto p = decoder.next()) {
        benchmark::DoNotOptimize(p->params.data());
        ++packets;
      }
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.counters["packets"] = static_cast<double>(packets);
}
BENCHMARK(BM_DecodeStatusStream)->Unit(benchmark::kMillisecond);

}  // namespace

// CLI11 in front of Google Benchmark's own flags (--benchmark_filter=..., passed through): --help
// is CLI11's, and an argument neither knows is a usage error of one line and exit code 2, where
// BENCHMARK_MAIN would exit 1.
int main(int argc, char** argv) {
  CLI::App app(
      "Throughput of the Protocol 2.0 streaming decoder on a stream of Sync Read replies, fed in "
      "64-byte chunks (target >= 50 MB/s, printed as bytes_per_second).",
      "mavi_bench_dcm_decoder");
  app.allow_extras();
  app.footer(
      "Google Benchmark's flags pass through, e.g. --benchmark_filter=REGEX, "
      "--benchmark_repetitions=N, --benchmark_min_time=S, --benchmark_format=console|json|csv, "
      "--benchmark_out=FILE.");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  std::vector<std::string> rest = app.remaining();
  rest.insert(rest.begin(), argv[0]);
  std::vector<char*> args;
  for (std::string& a : rest) args.push_back(a.data());
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (count > 1) {  // what benchmark::Initialize did not take either
    std::string unknown;
    for (int i = 1; i < count; ++i) unknown += std::string(i > 1 ? " " : "") + args[i];
    return mavi::cli::usage_error(app, std::string(count > 2 ? "The following arguments were"
                                                             : "The following argument was") +
                                           " not expected: " + unknown);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
