#include "mavi/demo/listener.hpp"

#include <cstdio>
#include <thread>

namespace mavi::demo {
namespace {

const auto kChatter =
    subscribes<std_msgs::msg::String>("<topic>", Qos::reliable(10), "as published", "");

}  // namespace

ComponentDescription Listener::describe() {
  ComponentDescription d;
  d.summary = "logs what it hears and checks the sequence numbers for loss, order and duplicates";
  d.parameters.declare("topic", "chatter", {.description = "topic to listen to"})
      .declare("depth", 10, {.description = "queue depth (KEEP_LAST)", .min = 1, .max = 10000})
      .declare("durability", "volatile",
               {.description = "transient_local also receives what was published before it joined",
                .choices = {"volatile", "transient_local"}})
      .declare("log_every", 1,
               {.description = "log one message in N (0: none)", .min = 0, .max = 1e9})
      .declare("work_s", 0.0,
               {.unit = "s",
                .description = "time spent per message (sleeps), to play a slow subscriber",
                .min = 0,
                .max = 10});
  d.topics = {kChatter.describe()};
  return d;
}

Listener::Listener(ComponentContext& context)
    : Component(context),
      log_every_(params().get<std::int64_t>("log_every")),
      work_(from_seconds(params().get<double>("work_s"))) {
  Qos qos = Qos::reliable(params().get<int>("depth"));
  if (params().get<std::string>("durability") == "transient_local") qos.transient_local();
  subscription_ = context.create_subscription(
      kChatter.with_qos(qos),
      [this](std::shared_ptr<const std_msgs::msg::String> m) { on_message(*m); },
      params().get<std::string>("topic"));
}

void Listener::on_message(const std_msgs::msg::String& message) {
  ++received_;
  if (log_every_ > 0 && received_ % static_cast<std::uint64_t>(log_every_) == 0) {
    log().info("heard '" + message.data() + "' on " + subscription_->topic());
  }
  const auto space = message.data().rfind(' ');
  std::int64_t seq = -1;
  try {
    seq = std::stoll(message.data().substr(space == std::string::npos ? 0 : space + 1));
  } catch (const std::exception&) {
    log().warn("message without a sequence number: '" + message.data() + "'");
  }
  if (seq >= 0) {
    if (!seen_.insert(seq).second) {
      ++duplicates_;
    } else if (last_ >= 0 && seq < last_) {
      ++out_of_order_;
    } else {
      if (last_ >= 0 && seq > last_ + 1) gaps_ += static_cast<std::uint64_t>(seq - last_ - 1);
      if (first_ < 0) first_ = seq;
      last_ = seq;
    }
    // A duplicate older than this window is beyond what any DDS history here keeps; forgetting
    // it keeps memory flat however long the demo runs.
    while (!seen_.empty() && *seen_.begin() < last_ - 100000) seen_.erase(seen_.begin());
  }
  if (work_.count() > 0) std::this_thread::sleep_for(work_);
}

void Listener::on_stop() {
  std::printf(
      "listener=%s received=%llu first=%lld last=%lld duplicates=%llu out_of_order=%llu "
      "gaps=%llu\n",
      name().c_str(), static_cast<unsigned long long>(received_), static_cast<long long>(first_),
      static_cast<long long>(last_), static_cast<unsigned long long>(duplicates_),
      static_cast<unsigned long long>(out_of_order_), static_cast<unsigned long long>(gaps_));
  std::fflush(stdout);
}

static const RegisterComponent<Listener> kRegistration{"mavi::Listener"};

}  // namespace mavi::demo
