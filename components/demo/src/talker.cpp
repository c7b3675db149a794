#include "mavi/demo/talker.hpp"

namespace mavi::demo {
namespace {

const auto kChatter = publishes<std_msgs::msg::String>("<topic>", Qos::reliable(10), "rate_hz",
                                                       "\"<prefix> <n>\", n counting from 1");

}  // namespace

ComponentDescription Talker::describe() {
  ComponentDescription d;
  d.summary = "publishes numbered greetings, to show the runtime at work";
  d.parameters.declare("topic", "chatter", {.description = "topic to publish on"})
      .declare("rate_hz", 2.0,
               {.unit = "Hz", .description = "publishing rate", .min = 0.01, .max = 10000})
      .declare("prefix", "hello", {.description = "text before the sequence number"})
      .declare("log_every", 1,
               {.description = "log one message in N (0: none)", .min = 0, .max = 1e9})
      .declare("count", 0,
               {.description = "stop after this many messages (0: never)", .min = 0, .max = 1e12})
      .declare("depth", 10, {.description = "history depth (KEEP_LAST)", .min = 1, .max = 10000})
      .declare("durability", "volatile",
               {.description = "transient_local keeps the last `depth` messages for late joiners",
                .choices = {"volatile", "transient_local"}});
  d.topics = {kChatter.describe()};
  return d;
}

Talker::Talker(ComponentContext& context)
    : Component(context),
      prefix_(params().get<std::string>("prefix")),
      limit_(static_cast<std::uint64_t>(params().get<std::int64_t>("count"))),
      log_every_(params().get<std::int64_t>("log_every")) {
  Qos qos = Qos::reliable(params().get<int>("depth"));
  if (params().get<std::string>("durability") == "transient_local") qos.transient_local();
  publisher_ = context.create_publisher(kChatter.with_qos(qos), params().get<std::string>("topic"));
  context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { tick(); });
}

void Talker::tick() {
  if (limit_ > 0 && count_ >= limit_) return;
  auto message = std::make_unique<std_msgs::msg::String>();
  message->data(prefix_ + " " + std::to_string(++count_));
  if (log_every_ > 0 && count_ % static_cast<std::uint64_t>(log_every_) == 0) {
    log().info("publishing '" + message->data() + "' on " + publisher_->topic());
  }
  publisher_->publish(std::move(message));
}

static const RegisterComponent<Talker> kRegistration{"mavi::Talker"};

}  // namespace mavi::demo
