#include "runtime_pair.hpp"

#include <signal.h>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "mavi/runtime/runtime.hpp"
#include "mavi_msgs/msg/BenchPayload.hpp"

namespace mavi::bench {
namespace {

using Payload = mavi_msgs::msg::BenchPayload;
using namespace std::chrono_literals;

// The latest acknowledged (seq, latency) pair, handed from a callback to the benchmark loop.
class AckWaiter {
 public:
  void ack(std::uint64_t seq, std::int64_t latency_ns) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seq_ = seq;
      latency_ns_ = latency_ns;
    }
    cv_.notify_one();
  }
  std::optional<std::int64_t> wait(std::uint64_t seq) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, 2s, [&] { return seq_ == seq; })) return std::nullopt;
    return latency_ns_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t seq_ = ~0ull;
  std::int64_t latency_ns_ = 0;
};

std::unique_ptr<Payload> make_payload(std::size_t bytes, std::uint64_t seq) {
  auto p = std::make_unique<Payload>();
  p->seq(seq);
  p->data().resize(bytes, static_cast<std::uint8_t>(seq));
  return p;
}

RuntimeOptions options(const std::string& name, int domain, bool dds) {
  RuntimeOptions o;
  o.process_name = name;
  o.enable_dds = dds;
  o.dds.domain_id = domain;
  o.diagnostics_period = Duration(0);
  return o;
}

const Qos kQos = Qos::reliable(1);

}  // namespace

void run_intra() {
  Runtime runtime(options("bench_intra", 0, false));
  auto publisher = runtime.create_context("pub").create_publisher<Payload>("bench_data", kQos);
  AckWaiter waiter;
  auto sub = runtime.create_context("sub").create_subscription<Payload>(
      "bench_data", kQos, [&](std::shared_ptr<const Payload> p) {
        waiter.ack(p->seq(), monotonic_ns() - p->send_time_ns());
      });
  runtime.start();
  for (const Case& c : cases()) {
    run_case("intra", c, [&](std::size_t bytes, std::uint64_t seq) {
      auto p = make_payload(bytes, seq);
      p->send_time_ns(monotonic_ns());
      publisher->publish(std::move(p));
      return waiter.wait(seq);
    });
  }
}

void run_inter(int domain) {
  const int child = spawn_self({"--echo", "runtime", "--domain", std::to_string(domain)});
  {
    Runtime runtime(options("bench_inter_pub", domain, true));
    auto& ctx = runtime.create_context("pub");
    auto publisher = ctx.create_publisher<Payload>("bench_data", kQos);
    AckWaiter waiter;
    auto sub = ctx.create_subscription<Payload>(
        "bench_ack", kQos,
        [&](std::shared_ptr<const Payload> p) { waiter.ack(p->seq(), p->send_time_ns()); });
    runtime.start();
    for (int i = 0; i < 1000 && publisher->subscriber_count() == 0; ++i)
      std::this_thread::sleep_for(10ms);
    std::this_thread::sleep_for(200ms);  // let the ack topic match too
    for (const Case& c : cases()) {
      run_case("inter", c, [&](std::size_t bytes, std::uint64_t seq) {
        auto p = make_payload(bytes, seq);
        p->send_time_ns(monotonic_ns());
        publisher->publish(std::move(p));
        return waiter.wait(seq);
      });
    }
  }
  stop_child(child);
}

int run_runtime_echo(int domain) {
  Runtime runtime(options("bench_echo", domain, true));
  auto& ctx = runtime.create_context("echo");
  auto ack = ctx.create_publisher<Payload>("bench_ack", kQos);
  auto sub =
      ctx.create_subscription<Payload>("bench_data", kQos, [&](std::shared_ptr<const Payload> p) {
        const std::int64_t latency = monotonic_ns() - p->send_time_ns();
        auto a = std::make_unique<Payload>();
        a->seq(p->seq());
        a->send_time_ns(latency);
        ack->publish(std::move(a));
      });
  runtime.start();
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  int sig = 0;
  sigwait(&set, &sig);
  return 0;
}

}  // namespace mavi::bench
