// mavi_bench_dcm_decoder: throughput of the streaming decoder on a stream of Sync Read replies
// (status packets of 10 data bytes, as the DCM's 100 Hz cycle receives them), fed in 64-byte
// chunks as a serial port delivers them. The target is >= 50 MB/s (Google Benchmark prints the
// rate as bytes_per_second).
#include <benchmark/benchmark.h>

#include <random>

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

BENCHMARK_MAIN();
