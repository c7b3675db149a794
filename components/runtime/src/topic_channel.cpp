#include "mavi/runtime/topic_channel.hpp"

#include <fastdds/dds/topic/TopicDataType.hpp>

#include "mavi/runtime/logger.hpp"

namespace mavi {

TopicChannel::TopicChannel(std::string topic, std::string type_name, DdsTypeHooks hooks,
                           DdsParticipant* participant, std::shared_ptr<Clock> clock)
    : topic_(std::move(topic)),
      type_name_(std::move(type_name)),
      hooks_(std::move(hooks)),
      participant_(participant),
      clock_(std::move(clock)) {}

TopicChannel::~TopicChannel() { close_dds(); }

void TopicChannel::add_publisher(const Qos& qos) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (qos.durability == Qos::Durability::kTransientLocal) {
    always_write_ = true;
    latched_depth_ = std::max<std::size_t>(latched_depth_, static_cast<std::size_t>(qos.depth));
  }
  if (participant_ && !writer_) {
    writer_ = participant_->create_writer(topic_, hooks_.make_type_support(), qos);
    writer_qos_ = qos;
  } else if (writer_ && !(qos == writer_qos_)) {
    Logger("topic/" + topic_)
        .warn("a second publisher asks for " + qos.to_string() +
              "; the process's DDS writer keeps " + writer_qos_.to_string());
  }
}

void TopicChannel::add_sink(const std::shared_ptr<MessageSink>& sink) {
  std::deque<ErasedMessage> replay;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sinks_.push_back(sink);
    if (sink->qos().durability == Qos::Durability::kTransientLocal) replay = latched_;
    if (participant_ && !reader_) {
      std::weak_ptr<TopicChannel> self = weak_from_this();
      reader_ =
          participant_->create_reader(topic_, hooks_.make_type_support(), sink->qos(),
                                      hooks_.make_sample, [self](std::shared_ptr<void> sample) {
                                        if (auto channel = self.lock())
                                          channel->deliver_from_dds(std::move(sample));
                                      });
      reader_qos_ = sink->qos();
    } else if (reader_ && !(sink->qos() == reader_qos_)) {
      // One DDS reader per topic and process: what it receives from other processes follows the
      // first subscription's QoS. Say so rather than let, e.g., a late transient-local subscriber
      // silently miss a remote latched value.
      Logger("topic/" + topic_)
          .warn("a second subscription asks for " + sink->qos().to_string() +
                "; the process's DDS reader keeps " + reader_qos_.to_string());
    }
  }
  for (const auto& m : replay) sink->deliver(m, false);
}

void TopicChannel::remove_sink(const MessageSink* sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(sinks_, [sink](const auto& s) { return s.get() == sink; });
}

std::vector<std::shared_ptr<MessageSink>> TopicChannel::sinks_snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sinks_;
}

void TopicChannel::publish(const ErasedMessage& message) {
  const std::int64_t now = to_ns(clock_->now());
  if (published_.fetch_add(1) == 0) first_ns_ = now;
  last_ns_ = now;

  std::shared_ptr<DdsWriter> writer;
  bool write = false;
  std::vector<std::shared_ptr<MessageSink>> sinks;
  std::shared_ptr<const PublishObserver> observer;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sinks = sinks_;
    observer = observer_;
    if (latched_depth_ > 0) {
      latched_.push_back(message);
      while (latched_.size() > latched_depth_) latched_.pop_front();
    }
    write = writer_ && (always_write_ || writer_->remote_readers() > 0);
    if (write) writer = writer_;
  }
  if (observer) (*observer)(*this, message);
  for (const auto& sink : sinks) sink->deliver(message, false);
  if (write) writer->write(message.get());
}

std::vector<std::string> TopicChannel::frame_ids(const ErasedMessage& message) const {
  return hooks_.frame_ids && message ? hooks_.frame_ids(message.get()) : std::vector<std::string>{};
}

void TopicChannel::set_observer(std::shared_ptr<const PublishObserver> observer) {
  std::lock_guard<std::mutex> lock(mutex_);
  observer_ = std::move(observer);
}

void TopicChannel::deliver_from_dds(std::shared_ptr<void> sample) {
  const ErasedMessage message(std::move(sample));
  for (const auto& sink : sinks_snapshot()) sink->deliver(message, true);
}

void TopicChannel::count_received(bool remote) {
  const std::int64_t now = to_ns(clock_->now());
  if (received_.fetch_add(1) == 0) first_rx_ns_ = now;
  last_rx_ns_ = now;
  if (remote) ++received_remote_;
}

void TopicChannel::count_dropped() { ++dropped_; }

std::size_t TopicChannel::subscriber_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sinks_.size() + (writer_ ? static_cast<std::size_t>(writer_->remote_readers()) : 0);
}

TopicStats TopicChannel::stats() const {
  TopicStats s;
  s.topic = topic_;
  s.type = type_name_;
  s.published = published_;
  s.received = received_;
  s.received_remote = received_remote_;
  s.dropped = dropped_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (reader_) s.deadline_misses = reader_->deadline_misses();
  }
  // Rate over the span between the first and the last message: n messages span n-1 periods.
  auto rate = [](std::uint64_t n, std::int64_t first, std::int64_t last) {
    return n >= 2 && last > first ? (n - 1) / (static_cast<double>(last - first) * 1e-9) : 0.0;
  };
  s.hz = s.published > 0 ? rate(s.published, first_ns_, last_ns_)
                         : rate(s.received, first_rx_ns_, last_rx_ns_);
  return s;
}

void TopicChannel::close_dds(std::chrono::steady_clock::time_point flush_until) {
  std::unique_ptr<DdsReader> reader;
  std::shared_ptr<DdsWriter> writer;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    reader = std::move(reader_);
    writer = std::move(writer_);
  }
  const auto left = flush_until - std::chrono::steady_clock::now();
  if (writer && left.count() > 0) writer->flush(std::chrono::duration_cast<Duration>(left));
  // Destroyed outside the lock: a listener in flight may still be delivering.
}

}  // namespace mavi
