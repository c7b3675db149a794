#include "mavi/runtime/runtime.hpp"

#include <stdexcept>

#include "diagnostics_publisher.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/topic_name.hpp"

namespace mavi {

ComponentContext::ComponentContext(Runtime& runtime, std::string name, std::string type,
                                   Parameters parameters, Executor& executor)
    : runtime_(runtime),
      name_(std::move(name)),
      type_(std::move(type)),
      parameters_(std::move(parameters)),
      executor_(executor),
      log_(name_) {}

std::shared_ptr<Timer> ComponentContext::create_timer(Duration period,
                                                      std::function<void()> callback) {
  auto timer = executor_.add_timer(period, std::move(callback));
  std::lock_guard<std::mutex> lock(mutex_);
  timers_.push_back(timer);
  return timer;
}

std::vector<std::shared_ptr<Timer>> ComponentContext::timers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timers_;
}

void ComponentContext::detach() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& t : timers_) t->cancel();
  for (auto& [channel, sink] : sinks_) channel->remove_sink(sink);
  sinks_.clear();
}

std::shared_ptr<TopicChannel> ComponentContext::channel(const std::string& topic,
                                                        const std::string& type_name,
                                                        DdsTypeHooks hooks) {
  return runtime_.channel(topic, type_name, std::move(hooks));
}

std::vector<TopicStats> ComponentContext::topic_stats() const { return runtime_.topic_stats(); }

void ComponentContext::record(TopicDescription::Direction direction, const std::string& topic,
                              const char* type, const std::string& declared) {
  std::lock_guard<std::mutex> lock(mutex_);
  endpoints_.push_back({direction, topic, type, declared});
}

std::vector<Endpoint> ComponentContext::endpoints() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return endpoints_;
}

Qos ComponentContext::effective_qos(const std::string& topic, const Qos& code_default) const {
  return runtime_.effective_qos(topic, code_default);
}

Runtime::Runtime(RuntimeOptions options) : options_(std::move(options)) {
  clock_ = options_.clock ? options_.clock : std::make_shared<SteadyClock>();
  if (options_.enable_dds) {
    DdsOptions dds = options_.dds;
    dds.participant_name = options_.process_name;
    participant_ = std::make_unique<DdsParticipant>(dds);
  }
}

Runtime::~Runtime() { stop(); }

Executor& Runtime::executor(const std::string& name, const ThreadSettings& settings) {
  for (auto& e : executors_) {
    if (e->name() == name) return *e;
  }
  executors_.push_back(std::make_unique<Executor>(name, clock_, settings));
  if (started_) executors_.back()->start();
  return *executors_.back();
}

Runtime::Placed& Runtime::place(const std::string& name, const std::string& type,
                                const Parameters& parameters, const std::string& executor_name) {
  if (started_) throw std::logic_error("components must be added before the runtime starts");
  for (const auto& placed : components_) {
    if (placed.context->name() == name) {
      throw std::runtime_error("two components are named '" + name + "'");
    }
  }
  Executor& exec = executor(executor_name.empty() ? name : executor_name);
  Placed placed;
  placed.context = std::make_unique<ComponentContext>(*this, name, type, parameters, exec);
  components_.push_back(std::move(placed));
  return components_.back();
}

Component& Runtime::add_component(const std::string& type, const std::string& name,
                                  const Parameters& parameters, const std::string& executor_name) {
  const ComponentType& component_type = ComponentRegistry::instance().get(type);
  Placed& placed = place(name, type, parameters, executor_name);
  try {
    placed.component = component_type.factory(*placed.context);
    // What --describe says must be what runs: an endpoint the description does not declare is a
    // bug of the component, caught here before anything starts (port.hpp).
    const auto undeclared =
        endpoint_mismatches(component_type.description, placed.context->endpoints(), false);
    if (!undeclared.empty()) {
      std::string what;
      for (const auto& u : undeclared) what += "; " + u;
      throw std::logic_error("component '" + name + "' (" + type + ")" + what);
    }
  } catch (...) {
    // Whatever the constructor registered must not outlive it.
    placed.context->detach();
    components_.pop_back();
    throw;
  }
  return *placed.component;
}

ComponentContext& Runtime::create_context(const std::string& name, const std::string& executor_name,
                                          const Parameters& parameters) {
  return *place(name, "", parameters, executor_name).context;
}

void Runtime::start(bool threaded) {
  if (started_) return;
  if (options_.diagnostics_period.count() > 0 && !components_.empty()) {
    diagnostics_ = std::make_unique<DiagnosticsPublisher>(*this, executor("_diagnostics"),
                                                          options_.diagnostics_period);
  }
  warn_unused_qos_overrides();
  started_ = true;
  for (auto& placed : components_) {
    if (placed.component) placed.component->on_start();
  }
  if (threaded) {
    for (auto& e : executors_) e->start();
  }
}

void Runtime::warn_unused_qos_overrides() const {
  std::lock_guard<std::mutex> lock(channels_mutex_);
  for (const auto& [topic, override_] : options_.qos_overrides.entries()) {
    if (!channels_.count(topic)) {
      Logger(options_.process_name)
          .warn("qos override for topic '" + topic +
                "' matches no topic of this process (a typo?)");
    }
  }
}

void Runtime::stop() {
  if (stopped_) return;
  stopped_ = true;
  for (auto it = executors_.rbegin(); it != executors_.rend(); ++it) (*it)->stop();
  if (started_) {
    for (auto it = components_.rbegin(); it != components_.rend(); ++it) {
      if (it->component) it->component->on_stop();
    }
  }
  {
    // One shared budget, not one per topic: a reader that died must not stretch the stop to
    // topics × budget.
    const auto flush_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    std::lock_guard<std::mutex> lock(channels_mutex_);
    for (auto& [topic, channel] : channels_) channel->close_dds(flush_until);
  }
  diagnostics_.reset();
  // Components before their contexts, last built first.
  while (!components_.empty()) {
    components_.back().component.reset();
    components_.pop_back();
  }
}

std::size_t Runtime::spin_some() {
  std::size_t ran = 0;
  for (auto& e : executors_) ran += e->spin_some();
  return ran;
}

std::shared_ptr<TopicChannel> Runtime::channel(const std::string& name,
                                               const std::string& type_name, DdsTypeHooks hooks) {
  const std::string topic = normalize_topic_name(name);
  std::lock_guard<std::mutex> lock(channels_mutex_);
  auto it = channels_.find(topic);
  if (it != channels_.end()) {
    if (it->second->type_name() != type_name) {
      throw std::runtime_error("topic '" + topic + "' is used with two types: " +
                               it->second->type_name() + " and " + type_name);
    }
    return it->second;
  }
  auto channel = std::make_shared<TopicChannel>(topic, type_name, std::move(hooks),
                                                participant_.get(), clock_);
  if (observer_) channel->set_observer(observer_);
  channels_.emplace(topic, channel);
  return channel;
}

void Runtime::observe_publications(PublishObserver observer) {
  std::lock_guard<std::mutex> lock(channels_mutex_);
  observer_ = observer ? std::make_shared<const PublishObserver>(std::move(observer)) : nullptr;
  for (auto& [topic, channel] : channels_) channel->set_observer(observer_);
}

Qos Runtime::effective_qos(const std::string& topic, const Qos& code_default) const {
  const std::string name = normalize_topic_name(topic);
  Qos qos = options_.qos_overrides.apply(name, code_default);
  if (qos.depth < 1) {
    throw std::invalid_argument("topic '" + name + "': history depth " + std::to_string(qos.depth) +
                                " (must be >= 1)");
  }
  return qos;
}

std::vector<TopicStats> Runtime::topic_stats() const {
  std::lock_guard<std::mutex> lock(channels_mutex_);
  std::vector<TopicStats> out;
  for (const auto& [topic, channel] : channels_) out.push_back(channel->stats());
  return out;
}

std::vector<const ComponentContext*> Runtime::contexts() const {
  std::vector<const ComponentContext*> out;
  for (const auto& placed : components_) out.push_back(placed.context.get());
  return out;
}

}  // namespace mavi
