#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "mavi/runtime/executor.hpp"

namespace mavi {
namespace {

using namespace std::chrono_literals;

TEST(Timer, KeepsAFixedRateWithoutDrift) {
  // Deadlines are previous deadline + period: a late start does not shift later ticks.
  Timer timer(10ms, [] {});
  timer.arm(time_from_ns(0));
  EXPECT_EQ(to_ns(timer.next_deadline()), 10'000'000);
  // Fired 3 ms late, finished 4 ms late: the next deadline is still 20 ms.
  timer.fire(
      time_from_ns(13'000'000), [] { return time_from_ns(14'000'000); }, false);
  EXPECT_EQ(to_ns(timer.next_deadline()), 20'000'000);
  EXPECT_EQ(timer.stats().overruns, 0u);
}

TEST(Timer, CountsOverrunsAndSkipsWholeLostPeriodsOnARealClock) {
  Timer timer(10ms, [] {});
  timer.arm(time_from_ns(0));
  // The callback due at 10 ms ended at 45 ms: deadlines 20, 30, 40 are gone.
  timer.fire(
      time_from_ns(10'000'000), [] { return time_from_ns(45'000'000); }, false);
  const TimerStats s = timer.stats();
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_EQ(s.skipped, 2u);
  EXPECT_EQ(to_ns(timer.next_deadline()), 40'000'000) << "runs once now, keeps the phase";
}

TEST(Timer, MeasuresPeriodJitter) {
  Timer timer(10ms, [] {});
  timer.arm(time_from_ns(0));
  const std::int64_t starts[] = {10'000'000, 20'500'000, 30'000'000};
  for (auto t : starts)
    timer.fire(
        time_from_ns(t), [t] { return time_from_ns(t); }, false);
  const TimerStats s = timer.stats();
  EXPECT_EQ(s.fired, 3u);
  EXPECT_EQ(s.jitter_max, Duration(500'000));  // periods 10.5 ms and 9.5 ms
}

TEST(Timer, RejectsANonPositivePeriod) {
  EXPECT_THROW(Timer(Duration(0), [] {}), std::invalid_argument);
}

TEST(Executor, RunsPostedWorkInOrderOnItsThread) {
  Executor executor("worker", std::make_shared<SteadyClock>());
  std::vector<int> order;
  std::thread::id worker_thread;
  std::atomic<bool> done{false};
  executor.start();
  for (int i = 0; i < 100; ++i) {
    executor.post([&, i] {
      order.push_back(i);
      worker_thread = std::this_thread::get_id();
      if (i == 99) done = true;
    });
  }
  for (int i = 0; i < 2000 && !done; ++i) std::this_thread::sleep_for(1ms);
  executor.stop();
  ASSERT_EQ(order.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(order[i], i);
  EXPECT_NE(worker_thread, std::this_thread::get_id());
}

TEST(Executor, NeverRunsTwoCallbacksAtOnce) {
  Executor executor("serial", std::make_shared<SteadyClock>());
  std::atomic<int> inside{0}, max_inside{0}, ran{0};
  auto body = [&] {
    const int now = ++inside;
    max_inside = std::max(max_inside.load(), now);
    std::this_thread::sleep_for(50us);
    --inside;
    ++ran;
  };
  executor.add_timer(1ms, body);
  executor.start();
  std::vector<std::thread> posters;
  for (int t = 0; t < 3; ++t) {
    posters.emplace_back([&] {
      for (int i = 0; i < 100; ++i) executor.post(body);
    });
  }
  for (auto& t : posters) t.join();
  for (int i = 0; i < 3000 && ran < 300; ++i) std::this_thread::sleep_for(1ms);
  executor.stop();
  EXPECT_GE(ran.load(), 300);
  EXPECT_EQ(max_inside.load(), 1);
}

TEST(Executor, RealTimeSettingsDegradeWithAWarningInsteadOfFailing) {
  // Whether or not this process may use SCHED_FIFO, the executor must run its callbacks.
  ThreadSettings rt;
  rt.realtime_priority = 50;
  rt.cpu = 0;
  Executor executor("rt", std::make_shared<SteadyClock>(), rt);
  std::atomic<bool> ran{false};
  executor.post([&] { ran = true; });
  executor.start();
  for (int i = 0; i < 1000 && !ran; ++i) std::this_thread::sleep_for(1ms);
  executor.stop();
  EXPECT_TRUE(ran.load());
}

TEST(Executor, StopIsIdempotentAndDropsLaterWork) {
  Executor executor("stop", std::make_shared<SteadyClock>());
  executor.start();
  executor.stop();
  executor.stop();
  bool ran = false;
  executor.post([&] { ran = true; });
  EXPECT_EQ(executor.spin_some(), 0u);
  EXPECT_FALSE(ran);
}

}  // namespace
}  // namespace mavi
