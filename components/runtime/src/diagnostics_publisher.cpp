#include "diagnostics_publisher.hpp"

#include "diagnostic_msgs/msg/DiagnosticArray.hpp"
#include "mavi/runtime/runtime.hpp"

namespace mavi {
namespace {

std::string micros(Duration d) { return str(std::chrono::duration<double, std::micro>(d).count()); }

diagnostic_msgs::msg::KeyValue key_value(const std::string& key, const std::string& value) {
  diagnostic_msgs::msg::KeyValue kv;
  kv.key(key);
  kv.value(value);
  return kv;
}

}  // namespace

struct DiagnosticsPublisher::Impl {
  Runtime& runtime;
  std::shared_ptr<TopicChannel> channel;
  std::shared_ptr<Timer> timer;

  explicit Impl(Runtime& r) : runtime(r) {}

  // The process's topics: messages dropped from full subscriber queues and missed deadlines.
  diagnostic_msgs::msg::DiagnosticStatus topics_status() const {
    diagnostic_msgs::msg::DiagnosticStatus status;
    status.name(runtime.process_name() + "/topics");
    status.hardware_id(runtime.process_name());
    std::uint64_t misses = 0;
    for (const TopicStats& t : runtime.topic_stats()) {
      if (t.dropped)
        status.values().push_back(key_value(t.topic + ".dropped", std::to_string(t.dropped)));
      if (t.deadline_misses) {
        status.values().push_back(
            key_value(t.topic + ".deadline_misses", std::to_string(t.deadline_misses)));
        misses += t.deadline_misses;
      }
    }
    status.level(misses ? 1 : 0);
    status.message(misses ? "deadlines missed" : "ok");
    return status;
  }

  void publish() {
    auto array = std::make_unique<diagnostic_msgs::msg::DiagnosticArray>();
    const Time now = runtime.clock().now();
    array->header().stamp().sec(static_cast<std::int32_t>(to_ns(now) / 1000000000));
    array->header().stamp().nanosec(static_cast<std::uint32_t>(to_ns(now) % 1000000000));
    for (const ComponentContext* context : runtime.contexts()) {
      const Diagnostics::Report report = context->diagnostics().report();
      diagnostic_msgs::msg::DiagnosticStatus status;
      Diagnostics::Level level = report.level;
      status.name(context->name());
      status.hardware_id(runtime.process_name());
      std::string message = report.message;
      for (const auto& [key, value] : report.values)
        status.values().push_back(key_value(key, value));
      const auto timers = context->timers();
      for (std::size_t i = 0; i < timers.size(); ++i) {
        const TimerStats s = timers[i]->stats();
        const std::string prefix = "timer" + std::to_string(i) + ".";
        status.values().push_back(key_value(prefix + "period_us", micros(s.period)));
        status.values().push_back(key_value(prefix + "jitter_p99_us", micros(s.jitter_p99)));
        status.values().push_back(key_value(prefix + "jitter_max_us", micros(s.jitter_max)));
        status.values().push_back(key_value(prefix + "overruns", std::to_string(s.overruns)));
        status.values().push_back(key_value(prefix + "skipped", std::to_string(s.skipped)));
        if (s.skipped > 0 && level == Diagnostics::Level::kOk) {
          level = Diagnostics::Level::kWarn;
          message = "timer skipped " + std::to_string(s.skipped) + " ticks";
        }
      }
      status.level(static_cast<std::uint8_t>(level));
      status.message(message);
      array->status().push_back(std::move(status));
    }
    array->status().push_back(topics_status());
    channel->publish(ErasedMessage(
        std::shared_ptr<const diagnostic_msgs::msg::DiagnosticArray>(std::move(array))));
  }
};

DiagnosticsPublisher::DiagnosticsPublisher(Runtime& runtime, Executor& executor, Duration period)
    : impl_(std::make_unique<Impl>(runtime)) {
  using Msg = diagnostic_msgs::msg::DiagnosticArray;
  impl_->channel = runtime.channel("diagnostics", MessageTraits<Msg>::kName, type_hooks<Msg>());
  impl_->channel->add_publisher(runtime.effective_qos("diagnostics", Qos::reliable(10)));
  impl_->timer = executor.add_timer(period, [impl = impl_.get()] { impl->publish(); });
}

DiagnosticsPublisher::~DiagnosticsPublisher() { impl_->timer->cancel(); }

}  // namespace mavi
