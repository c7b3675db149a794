// Two runtimes in one test process have two DDS participants, so they talk exactly as two
// processes would (the multi-process test in tests/ checks the real thing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "mavi/runtime/runtime.hpp"
#include "mavi/runtime/testing/test_domain.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/String.hpp"

namespace mavi {
namespace {

using namespace std::chrono_literals;
using std_msgs::msg::String;

int test_domain() { return testing::claim_test_domain(); }

RuntimeOptions dds_options(const std::string& name) {
  RuntimeOptions o;
  o.process_name = name;
  o.dds.domain_id = test_domain();
  o.diagnostics_period = Duration(0);
  return o;
}

template <class Predicate>
bool wait_for(Predicate done, std::chrono::milliseconds limit = 10s) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

TEST(DdsTypes, WireNamesAreRos2s) {
  EXPECT_EQ(MessageTraits<sensor_msgs::msg::LaserScan>::PubSubType().getName(),
            std::string("sensor_msgs::msg::dds_::LaserScan_"));
  EXPECT_STREQ(MessageTraits<sensor_msgs::msg::LaserScan>::kName, "sensor_msgs/msg/LaserScan");
}

TEST(DdsTransport, DeliversAcrossParticipantsOnceAndInOrderWithoutEchoingBack) {
  // Declared before the runtimes, so they outlive every callback that touches them.
  std::mutex m;
  std::vector<std::string> heard_a, heard_b;
  Runtime a(dds_options("a"));
  Runtime b(dds_options("b"));
  auto& a_ctx = a.create_context("talker");
  auto publisher = a_ctx.create_publisher<String>("chatter", Qos::reliable(100));
  auto a_sub = a.create_context("local_listener")
                   .create_subscription<String>("chatter", Qos::reliable(100),
                                                [&](std::shared_ptr<const String> s) {
                                                  std::lock_guard<std::mutex> lock(m);
                                                  heard_a.push_back(s->data());
                                                });
  auto b_sub = b.create_context("remote_listener")
                   .create_subscription<String>("chatter", Qos::reliable(100),
                                                [&](std::shared_ptr<const String> s) {
                                                  std::lock_guard<std::mutex> lock(m);
                                                  heard_b.push_back(s->data());
                                                });
  a.start();
  b.start();
  ASSERT_TRUE(wait_for([&] { return publisher->subscriber_count() == 2; })) << "discovery failed";
  for (int i = 0; i < 50; ++i) {
    String s;
    s.data(std::to_string(i));
    publisher->publish(std::move(s));
  }
  ASSERT_TRUE(wait_for([&] {
    std::lock_guard<std::mutex> lock(m);
    return heard_b.size() >= 50 && heard_a.size() >= 50;
  }));
  std::this_thread::sleep_for(200ms);  // time for a duplicate, were there one
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(heard_a.size(), 50u)
      << "in-process subscriber got DDS echoes (or another test's traffic)";
  ASSERT_EQ(heard_b.size(), 50u);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(heard_a[i], std::to_string(i));
    EXPECT_EQ(heard_b[i], std::to_string(i));
  }
  const auto stats = b.topic_stats();
  EXPECT_EQ(stats.front().received_remote, 50u);
}

TEST(DdsTransport, TransientLocalReachesALateRemoteReader) {
  std::mutex m;
  std::vector<std::string> heard;
  Runtime a(dds_options("a"));
  auto publisher = a.create_context("mapper").create_publisher<String>("map", Qos::latched(1));
  a.start();
  for (int i = 1; i <= 3; ++i) {
    String s;
    s.data("map" + std::to_string(i));
    publisher->publish(std::move(s));
  }
  Runtime b(dds_options("b"));
  auto sub = b.create_context("late").create_subscription<String>(
      "map", Qos::latched(1), [&](std::shared_ptr<const String> s) {
        std::lock_guard<std::mutex> lock(m);
        heard.push_back(s->data());
      });
  b.start();
  ASSERT_TRUE(wait_for([&] {
    std::lock_guard<std::mutex> lock(m);
    return !heard.empty();
  }));
  std::this_thread::sleep_for(100ms);
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(heard, (std::vector<std::string>{"map3"}));
}

}  // namespace
}  // namespace mavi
