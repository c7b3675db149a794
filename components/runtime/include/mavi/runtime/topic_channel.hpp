#pragma once
// One topic inside one process: the meeting point of its publishers, its in-process subscribers and
// its DDS endpoints. Type-erased (messages travel as shared_ptr<const void>) so that this machinery
// is compiled once, not per message type; Publisher<T> and Subscription<T> restore the type.
//
// Delivery rules:
//  - publish() hands the very same object to every in-process subscriber: no copy, no
//    serialization, whatever its size.
//  - It is serialized (once, by Fast DDS) only when a reader in another process matches, or when
//    the topic is transient-local (a late remote reader must still get the last value).
//  - Samples this process wrote never come back to it through DDS.
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "mavi/runtime/clock.hpp"
#include "mavi/runtime/dds_transport.hpp"
#include "mavi/runtime/frame_ids.hpp"
#include "mavi/runtime/message_traits.hpp"
#include "mavi/runtime/qos.hpp"

namespace mavi {

using ErasedMessage = std::shared_ptr<const void>;

// An in-process subscriber as the channel sees it.
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  // `remote`: the message came from another process through DDS.
  virtual void deliver(const ErasedMessage& message, bool remote) = 0;
  virtual const Qos& qos() const = 0;
};

struct TopicStats {
  std::string topic;
  std::string type;                   // ROS 2 name, e.g. "std_msgs/msg/String"
  std::uint64_t published = 0;        // by this process
  std::uint64_t received = 0;         // deliveries to this process's subscriber callbacks
  std::uint64_t received_remote = 0;  // of which came from other processes
  std::uint64_t dropped = 0;          // overwritten in a full subscriber queue (KEEP_LAST)
  std::uint64_t deadline_misses = 0;
  double hz = 0;  // publish rate here, else receive rate
};

// Everything a channel needs to reach DDS for its message type; built by Publisher/Subscription<T>.
// Plus what the type-erased channel cannot read itself: the frame ids a message names
// (frame_ids.hpp), for a publish observer.
struct DdsTypeHooks {
  std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>()> make_type_support;
  std::function<std::shared_ptr<void>()> make_sample;
  std::function<std::vector<std::string>(const void*)> frame_ids;  // empty: none known
};

// The hooks of message type T (whose generated "pkg/msg/T.hpp" must be included).
template <class T>
DdsTypeHooks type_hooks() {
  using Support = typename MessageTraits<T>::PubSubType;
  return DdsTypeHooks{
      [] { return std::unique_ptr<eprosima::fastdds::dds::TopicDataType>(new Support()); },
      [] { return std::static_pointer_cast<void>(std::make_shared<T>()); },
      [](const void* message) {
        std::vector<std::string> ids;
        collect_frame_ids(*static_cast<const T*>(message), ids);
        return ids;
      }};
}

class TopicChannel;
// Sees every message published in a process, on the publisher's thread, before the subscribers
// (tests and introspection: which frames the running robot names). It must be quick and
// thread-safe, and must not publish.
using PublishObserver = std::function<void(const TopicChannel&, const ErasedMessage&)>;

class TopicChannel : public std::enable_shared_from_this<TopicChannel> {
 public:
  TopicChannel(std::string topic, std::string type_name, DdsTypeHooks hooks,
               DdsParticipant* participant, std::shared_ptr<Clock> clock);
  ~TopicChannel();

  const std::string& topic() const { return topic_; }
  const std::string& type_name() const { return type_name_; }

  // A publisher with `qos` exists in this process: creates the DDS writer (first one decides its
  // QoS) and, for transient-local, the in-process cache of the last `depth` messages.
  void add_publisher(const Qos& qos);
  // An in-process subscriber: creates the DDS reader (first one decides its QoS) and replays the
  // transient-local cache to it.
  void add_sink(const std::shared_ptr<MessageSink>& sink);
  void remove_sink(const MessageSink* sink);

  void publish(const ErasedMessage& message);
  void count_received(bool remote);
  void count_dropped();
  TopicStats stats() const;

  // Local subscribers plus matched readers in other processes.
  std::size_t subscriber_count() const;

  // The frame ids `message` (of this channel's type) names, as frame_ids.hpp reads them.
  std::vector<std::string> frame_ids(const ErasedMessage& message) const;
  // Null: none. Set by the runtime (Runtime::observe_publications).
  void set_observer(std::shared_ptr<const PublishObserver> observer);

  // Drops the DDS endpoints (their listeners may call into the channel until they are gone), first
  // giving reliable readers until `flush_until` (steady clock) to acknowledge the last samples, so
  // that a clean stop delivers what was published.
  void close_dds(std::chrono::steady_clock::time_point flush_until = {});

 private:
  void deliver_from_dds(std::shared_ptr<void> sample);
  std::vector<std::shared_ptr<MessageSink>> sinks_snapshot() const;

  const std::string topic_;
  const std::string type_name_;
  const DdsTypeHooks hooks_;
  DdsParticipant* const participant_;
  const std::shared_ptr<Clock> clock_;

  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<MessageSink>> sinks_;
  std::shared_ptr<DdsWriter> writer_;
  std::unique_ptr<DdsReader> reader_;
  Qos writer_qos_, reader_qos_;  // of the first publisher / subscriber: the DDS endpoints'
  bool always_write_ = false;    // transient-local: serialize even without a remote reader yet
  std::size_t latched_depth_ = 0;
  std::deque<ErasedMessage> latched_;
  std::shared_ptr<const PublishObserver> observer_;

  std::atomic<std::uint64_t> published_{0}, received_{0}, received_remote_{0}, dropped_{0};
  std::atomic<std::int64_t> first_ns_{0}, last_ns_{0};        // of publishes
  std::atomic<std::int64_t> first_rx_ns_{0}, last_rx_ns_{0};  // of receptions
};

}  // namespace mavi
