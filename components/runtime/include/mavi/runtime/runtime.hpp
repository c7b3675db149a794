#pragma once
// The runtime of one process: its clock, its DDS participant, its topics, its executors and the
// components placed in it. The bringup builds one from a launch file; tests build one directly.
//
// Lifecycle: add components (constructors declare their endpoints and timers) -> start()
// (on_start in order, then executors) -> stop() (executors, then on_stop in reverse order, then DDS
// endpoints, then the components in reverse order). stop() is idempotent and runs at destruction.
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "mavi/runtime/clock.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/dds_transport.hpp"
#include "mavi/runtime/executor.hpp"
#include "mavi/runtime/qos.hpp"
#include "mavi/runtime/topic_channel.hpp"

namespace mavi {

class DiagnosticsPublisher;

struct RuntimeOptions {
  std::string process_name = "mavi";
  std::shared_ptr<Clock> clock;  // null: SteadyClock
  bool enable_dds = true;        // false: in-process only (unit tests, tools)
  DdsOptions dds;
  QosOverrides qos_overrides;
  Duration diagnostics_period = std::chrono::seconds(1);  // 0: do not publish `diagnostics`
};

class Runtime {
 public:
  explicit Runtime(RuntimeOptions options);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // Gets or creates the executor (thread) of that name; settings apply on creation only.
  Executor& executor(const std::string& name, const ThreadSettings& settings = {});

  // Builds a registered component type. `executor_name` empty: a thread of its own, named after
  // the component. Throws if the runtime already started or the name is taken.
  Component& add_component(const std::string& type, const std::string& name,
                           const Parameters& parameters, const std::string& executor_name = "");

  // A context with no component class around it: for tests and tools that publish and subscribe
  // directly. Same placement rules as add_component.
  ComponentContext& create_context(const std::string& name, const std::string& executor_name = "",
                                   const Parameters& parameters = {});

  // `threaded` false: no threads are started; drive the process with spin_some() (tests).
  void start(bool threaded = true);
  void stop();
  // Runs everything due now on every executor, in order of creation; returns callbacks run.
  std::size_t spin_some();

  // `observer` sees every message published in this process from now on, on every topic, those
  // created later included (see PublishObserver). One at a time: a second call replaces it.
  void observe_publications(PublishObserver observer);

  Clock& clock() const { return *clock_; }
  const std::string& process_name() const { return options_.process_name; }
  std::vector<TopicStats> topic_stats() const;
  DdsParticipant* dds() const { return participant_.get(); }

  // For ComponentContext.
  std::shared_ptr<TopicChannel> channel(const std::string& topic, const std::string& type_name,
                                        DdsTypeHooks hooks);
  Qos effective_qos(const std::string& topic, const Qos& code_default) const;
  std::vector<const ComponentContext*> contexts() const;

 private:
  struct Placed {
    std::unique_ptr<ComponentContext> context;
    std::unique_ptr<Component> component;  // null for a bare context
  };
  void warn_unused_qos_overrides() const;
  Placed& place(const std::string& name, const std::string& type, const Parameters& parameters,
                const std::string& executor_name);

  RuntimeOptions options_;
  std::shared_ptr<Clock> clock_;
  std::unique_ptr<DdsParticipant> participant_;
  mutable std::mutex channels_mutex_;
  std::map<std::string, std::shared_ptr<TopicChannel>> channels_;
  std::shared_ptr<const PublishObserver> observer_;  // under channels_mutex_
  std::vector<std::unique_ptr<Executor>> executors_;
  std::vector<Placed> components_;
  std::unique_ptr<DiagnosticsPublisher> diagnostics_;
  bool started_ = false;
  bool stopped_ = false;
};

}  // namespace mavi
