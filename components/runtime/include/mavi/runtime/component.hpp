#pragma once
// Components, as rclcpp composition knows them: a class constructed from a context, registered
// under a type name, placed in a process and a thread by the launch file, never by itself.
//
//   class Talker : public mavi::Component {
//    public:
//     static mavi::ComponentDescription describe();       // parameters and topics, for the
//     explicit Talker(mavi::ComponentContext& ctx);       //   registry and --describe
//   };
//   static const mavi::RegisterComponent<Talker> kRegistration{"mavi::Talker"};
//
// The constructor declares publishers, subscriptions and timers through the context; nothing
// runs until the runtime starts the executors, after every component of the process is built.
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "mavi/runtime/clock.hpp"
#include "mavi/runtime/diagnostics.hpp"
#include "mavi/runtime/executor.hpp"
#include "mavi/runtime/logger.hpp"
#include "mavi/runtime/message_traits.hpp"
#include "mavi/runtime/parameters.hpp"
#include "mavi/runtime/port.hpp"
#include "mavi/runtime/publisher.hpp"
#include "mavi/runtime/qos.hpp"
#include "mavi/runtime/subscription.hpp"

namespace mavi {

class Runtime;

// An endpoint a context created: what the runtime checks against the component's description.
struct Endpoint {
  TopicDescription::Direction direction;
  std::string topic;     // as created
  std::string type;      // ROS 2 name
  std::string declared;  // the port's declared name; empty: created without a port
};

class ComponentContext {
 public:
  ComponentContext(Runtime& runtime, std::string name, std::string type, Parameters parameters,
                   Executor& executor);

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }
  const Parameters& params() const { return parameters_; }
  Clock& clock() const { return executor_.clock(); }
  Time now() const { return executor_.clock().now(); }
  const Logger& log() const { return log_; }
  Diagnostics& diagnostics() { return diagnostics_; }
  const Diagnostics& diagnostics() const { return diagnostics_; }
  Executor& executor() { return executor_; }

  template <class T>
  std::shared_ptr<Publisher<T>> create_publisher(const std::string& topic, const Qos& qos = {});

  template <class T>
  std::shared_ptr<Subscription<T>> create_subscription(
      const std::string& topic, const Qos& qos,
      std::function<void(std::shared_ptr<const T>)> callback);

  // From a declared port (port.hpp): `fill` fills the placeholders of its name, if it has any.
  template <class T>
  std::shared_ptr<Publisher<T>> create_publisher(const Port<T>& port, const TopicFill& fill = {});

  template <class T>
  std::shared_ptr<Subscription<T>> create_subscription(
      const Port<T>& port,
      std::type_identity_t<std::function<void(std::shared_ptr<const T>)>> callback,
      const TopicFill& fill = {});

  std::shared_ptr<Timer> create_timer(Duration period, std::function<void()> callback);

  // Every publisher and subscription this context created, in order.
  std::vector<Endpoint> endpoints() const;

  // The process's topics and their counters (for status lines; see topic_channel.hpp).
  std::vector<TopicStats> topic_stats() const;
  std::vector<std::shared_ptr<Timer>> timers() const;

  // Cancels this context's timers and unsubscribes its subscriptions: nothing will call into the
  // component any more (used when its constructor threw).
  void detach();

 private:
  template <class T>
  std::shared_ptr<TopicChannel> channel(const std::string& topic);
  std::shared_ptr<TopicChannel> channel(const std::string& topic, const std::string& type_name,
                                        DdsTypeHooks hooks);
  Qos effective_qos(const std::string& topic, const Qos& code_default) const;
  template <class T>
  std::shared_ptr<Publisher<T>> make_publisher(const std::string& topic, const Qos& qos,
                                               const std::string& declared);
  template <class T>
  std::shared_ptr<Subscription<T>> make_subscription(
      const std::string& topic, const Qos& qos,
      std::function<void(std::shared_ptr<const T>)> callback, const std::string& declared);
  void record(TopicDescription::Direction direction, const std::string& topic, const char* type,
              const std::string& declared);

  Runtime& runtime_;
  const std::string name_;
  const std::string type_;
  const Parameters parameters_;
  Executor& executor_;
  const Logger log_;
  Diagnostics diagnostics_;
  mutable std::mutex mutex_;  // timers may be created from callbacks while diagnostics read them
  std::vector<std::shared_ptr<Timer>> timers_;
  std::vector<std::pair<std::shared_ptr<TopicChannel>, const MessageSink*>> sinks_;
  std::vector<Endpoint> endpoints_;
};

class Component {
 public:
  explicit Component(ComponentContext& context) : context_(context) {}
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  // Called on the main thread: on_start after every component is built and before the executors
  // run; on_stop after the executors stopped, in reverse order of start.
  virtual void on_start() {}
  virtual void on_stop() {}

  const std::string& name() const { return context_.name(); }

 protected:
  ComponentContext& context() const { return context_; }
  const Logger& log() const { return context_.log(); }
  const Parameters& params() const { return context_.params(); }

 private:
  ComponentContext& context_;
};

template <class T>
std::shared_ptr<TopicChannel> ComponentContext::channel(const std::string& topic) {
  return channel(topic, MessageTraits<T>::kName, type_hooks<T>());
}

template <class T>
std::shared_ptr<Publisher<T>> ComponentContext::make_publisher(const std::string& topic,
                                                               const Qos& qos,
                                                               const std::string& declared) {
  const Qos effective = effective_qos(topic, qos);
  auto ch = channel<T>(topic);
  ch->add_publisher(effective);
  record(TopicDescription::Direction::kPublishes, topic, MessageTraits<T>::kName, declared);
  return std::make_shared<Publisher<T>>(std::move(ch), effective, log_);
}

template <class T>
std::shared_ptr<Subscription<T>> ComponentContext::make_subscription(
    const std::string& topic, const Qos& qos,
    std::function<void(std::shared_ptr<const T>)> callback, const std::string& declared) {
  const Qos effective = effective_qos(topic, qos);
  auto ch = channel<T>(topic);
  auto subscription =
      std::make_shared<Subscription<T>>(ch, effective, executor_, std::move(callback));
  ch->add_sink(subscription);
  record(TopicDescription::Direction::kSubscribes, topic, MessageTraits<T>::kName, declared);
  std::lock_guard<std::mutex> lock(mutex_);
  sinks_.emplace_back(std::move(ch), subscription.get());
  return subscription;
}

template <class T>
std::shared_ptr<Publisher<T>> ComponentContext::create_publisher(const std::string& topic,
                                                                 const Qos& qos) {
  return make_publisher<T>(topic, qos, "");
}

template <class T>
std::shared_ptr<Subscription<T>> ComponentContext::create_subscription(
    const std::string& topic, const Qos& qos,
    std::function<void(std::shared_ptr<const T>)> callback) {
  return make_subscription<T>(topic, qos, std::move(callback), "");
}

template <class T>
std::shared_ptr<Publisher<T>> ComponentContext::create_publisher(const Port<T>& port,
                                                                 const TopicFill& fill) {
  return make_publisher<T>(fill_topic(port.topic, fill), port.qos, port.topic);
}

template <class T>
std::shared_ptr<Subscription<T>> ComponentContext::create_subscription(
    const Port<T>& port,
    std::type_identity_t<std::function<void(std::shared_ptr<const T>)>> callback,
    const TopicFill& fill) {
  return make_subscription<T>(fill_topic(port.topic, fill), port.qos, std::move(callback),
                              port.topic);
}

}  // namespace mavi
