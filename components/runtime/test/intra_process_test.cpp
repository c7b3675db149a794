#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "diagnostic_msgs/msg/DiagnosticArray.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi_msgs/msg/BenchPayload.hpp"
#include "std_msgs/msg/String.hpp"

namespace mavi {
namespace {

using namespace std::chrono_literals;
using std_msgs::msg::String;

RuntimeOptions in_process_only(std::shared_ptr<Clock> clock = nullptr) {
  RuntimeOptions o;
  o.enable_dds = false;
  o.clock = std::move(clock);
  o.diagnostics_period = Duration(0);
  return o;
}

template <class Predicate>
bool wait_for(Predicate done, std::chrono::milliseconds limit = 5s) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(IntraProcess, EverySubscriberReceivesTheVeryObjectPublished) {
  Runtime runtime(in_process_only());
  auto& pub_ctx = runtime.create_context("pub");
  auto publisher = pub_ctx.create_publisher<mavi_msgs::msg::BenchPayload>("frames");
  constexpr int kSubscribers = 4;
  std::atomic<const void*> seen[kSubscribers] = {};
  std::vector<std::shared_ptr<Subscription<mavi_msgs::msg::BenchPayload>>> subs;
  for (int i = 0; i < kSubscribers; ++i) {
    // Each on its own executor (thread), as separate components would be.
    auto& ctx = runtime.create_context("sub" + std::to_string(i));
    subs.push_back(ctx.create_subscription<mavi_msgs::msg::BenchPayload>(
        "frames", Qos::reliable(1),
        [&seen, i](std::shared_ptr<const mavi_msgs::msg::BenchPayload> m) { seen[i] = m.get(); }));
  }
  runtime.start();
  auto message = std::make_unique<mavi_msgs::msg::BenchPayload>();
  message->data().resize(6 * 1024 * 1024, 0xAB);  // a stereo pair's worth
  const void* address = message.get();
  publisher->publish(std::move(message));
  ASSERT_TRUE(wait_for([&] {
    for (auto& s : seen) {
      if (!s.load()) return false;
    }
    return true;
  }));
  for (auto& s : seen) EXPECT_EQ(s.load(), address);
}

TEST(IntraProcess, AFullQueueDropsTheOldestAndCountsIt) {
  Runtime runtime(in_process_only());
  auto& ctx = runtime.create_context("node");
  auto publisher = ctx.create_publisher<String>("chatter");
  std::vector<std::string> heard;
  auto sub = ctx.create_subscription<String>(
      "chatter", Qos::reliable(2),
      [&](std::shared_ptr<const String> m) { heard.push_back(m->data()); });
  runtime.start(false);
  for (int i = 1; i <= 5; ++i) {
    String m;
    m.data("m" + std::to_string(i));
    publisher->publish(std::move(m));
  }
  runtime.spin_some();
  EXPECT_EQ(heard, (std::vector<std::string>{"m4", "m5"}));
  const TopicStats stats = runtime.topic_stats().front();
  EXPECT_EQ(stats.published, 5u);
  EXPECT_EQ(stats.received, 2u);
  EXPECT_EQ(stats.dropped, 3u);
}

TEST(IntraProcess, TransientLocalReplaysTheLastValuesToALateSubscriber) {
  Runtime runtime(in_process_only());
  auto& ctx = runtime.create_context("node");
  auto publisher = ctx.create_publisher<String>("map", Qos::latched(2));
  for (int i = 1; i <= 3; ++i) {
    String m;
    m.data("map" + std::to_string(i));
    publisher->publish(std::move(m));
  }
  std::vector<std::string> late, volatile_late;
  auto sub = ctx.create_subscription<String>(
      "map", Qos::latched(5), [&](std::shared_ptr<const String> m) { late.push_back(m->data()); });
  auto sub2 = ctx.create_subscription<String>(
      "map", Qos::reliable(5),
      [&](std::shared_ptr<const String> m) { volatile_late.push_back(m->data()); });
  runtime.start(false);
  runtime.spin_some();
  EXPECT_EQ(late, (std::vector<std::string>{"map2", "map3"}));
  EXPECT_TRUE(volatile_late.empty());
}

TEST(IntraProcess, OneTopicWithTwoTypesIsAnError) {
  Runtime runtime(in_process_only());
  auto& ctx = runtime.create_context("node");
  ctx.create_publisher<String>("x");
  EXPECT_THROW(ctx.create_publisher<mavi_msgs::msg::BenchPayload>("x"), std::runtime_error);
}

TEST(IntraProcess, PublishingNullIsIgnored) {
  Runtime runtime(in_process_only());
  auto& ctx = runtime.create_context("node");
  auto publisher = ctx.create_publisher<String>("x");
  publisher->publish(std::unique_ptr<String>());
  EXPECT_EQ(runtime.topic_stats().front().published, 0u);
}

TEST(Diagnostics, EveryComponentReportsItsHealthAndTimerStats) {
  auto clock = std::make_shared<SimClock>();
  RuntimeOptions options = in_process_only(clock);
  options.diagnostics_period = 1s;
  Runtime runtime(options);
  auto& worker = runtime.create_context("worker");
  worker.create_timer(10ms, [] {});
  worker.diagnostics().set_status(Diagnostics::Level::kWarn, "battery low");
  worker.diagnostics().set_value("voltage_v", 10.5);
  std::vector<diagnostic_msgs::msg::DiagnosticArray> arrays;
  auto& monitor = runtime.create_context("monitor");
  auto sub = monitor.create_subscription<diagnostic_msgs::msg::DiagnosticArray>(
      "diagnostics", Qos::reliable(10),
      [&](std::shared_ptr<const diagnostic_msgs::msg::DiagnosticArray> m) {
        arrays.push_back(*m);
      });
  auto publisher = worker.create_publisher<String>("t");
  auto slow = monitor.create_subscription<String>("t", Qos::reliable(1),
                                                  [](std::shared_ptr<const String>) {});
  runtime.start(false);
  for (int i = 0; i < 3; ++i) publisher->publish(String());  // a depth-1 queue drops two
  runtime.spin_some();
  for (int i = 0; i < 100; ++i) {
    clock->advance(10ms);
    runtime.spin_some();
  }
  runtime.spin_some();  // the monitor's executor runs before the diagnostics one in a pass
  ASSERT_EQ(arrays.size(), 1u);
  const auto& statuses = arrays.front().status();
  auto it = std::find_if(statuses.begin(), statuses.end(),
                         [](const auto& s) { return s.name() == "worker"; });
  ASSERT_NE(it, statuses.end());
  EXPECT_EQ(it->level(), 1);
  EXPECT_EQ(it->message(), "battery low");
  std::map<std::string, std::string> values;
  for (const auto& kv : it->values()) values[kv.key()] = kv.value();
  EXPECT_EQ(values["voltage_v"], "10.5");
  EXPECT_EQ(values["timer0.period_us"], "10000");
  EXPECT_EQ(values["timer0.jitter_p99_us"], "0");
  EXPECT_EQ(values["timer0.overruns"], "0");
  auto topics = std::find_if(statuses.begin(), statuses.end(),
                             [](const auto& s) { return s.name() == "mavi/topics"; });
  ASSERT_NE(topics, statuses.end());
  ASSERT_EQ(topics->values().size(), 1u);
  EXPECT_EQ(topics->values()[0].key(), "t.dropped");
  EXPECT_EQ(topics->values()[0].value(), "2");
}

}  // namespace
}  // namespace mavi

namespace mavi {
namespace {

TEST(TopicNames, ALeadingSlashNamesTheSameTopic) {
  Runtime runtime(in_process_only());
  auto& ctx = runtime.create_context("node");
  auto publisher = ctx.create_publisher<String>("/chatter");
  int heard = 0;
  auto sub = ctx.create_subscription<String>("chatter", Qos::reliable(5),
                                             [&](std::shared_ptr<const String>) { ++heard; });
  runtime.start(false);
  publisher->publish(String());
  runtime.spin_some();
  EXPECT_EQ(heard, 1);
}

TEST(TopicNames, InvalidNamesAreRejected) {
  Runtime runtime(in_process_only());
  auto& ctx = runtime.create_context("node");
  for (const char* bad : {"", "/", "a b", "a//b", "a/", "1abc", "a/2b", "caf\xc3\xa9"}) {
    EXPECT_THROW(ctx.create_publisher<String>(bad), std::invalid_argument) << "'" << bad << "'";
  }
}

TEST(Qos, AZeroDepthIsRejected) {
  Runtime runtime(in_process_only());
  auto& ctx = runtime.create_context("node");
  EXPECT_THROW(ctx.create_publisher<String>("x", Qos::reliable(0)), std::invalid_argument);
  EXPECT_THROW(ctx.create_subscription<String>("x", Qos().keep_last(0),
                                               [](std::shared_ptr<const String>) {}),
               std::invalid_argument);
}

// A component whose constructor registers a timer and a subscription, then fails.
class FailsHalfway : public Component {
 public:
  static ComponentDescription describe() { return {"fails in its constructor", {}, {}}; }
  explicit FailsHalfway(ComponentContext& c) : Component(c) {
    c.create_timer(std::chrono::milliseconds(10), [this] { ++ticks_; });
    sub_ = c.create_subscription<String>("x", Qos::reliable(5),
                                         [this](std::shared_ptr<const String>) { ++ticks_; });
    throw std::runtime_error("hardware not found");
  }

 private:
  int ticks_ = 0;
  std::shared_ptr<Subscription<String>> sub_;
};
const RegisterComponent<FailsHalfway> kFailsHalfway{"test::FailsHalfway"};

TEST(Runtime, AComponentWhoseConstructorThrowsLeavesNothingBehind) {
  auto clock = std::make_shared<SimClock>();
  Runtime runtime(in_process_only(clock));
  EXPECT_THROW(runtime.add_component("test::FailsHalfway", "bad", Parameters()),
               std::runtime_error);
  auto publisher = runtime.create_context("pub").create_publisher<String>("x");
  runtime.start(false);
  publisher->publish(String());
  clock->advance(std::chrono::milliseconds(100));
  // Its timer and subscription would call into a destroyed object: they must be gone.
  EXPECT_EQ(runtime.spin_some(), 0u);
  EXPECT_EQ(runtime.topic_stats().front().received, 0u);
}

}  // namespace
}  // namespace mavi
