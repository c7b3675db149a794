#pragma once
// Subscription<T>: calls back on its component's executor with a shared_ptr<const T>.
//
// Each subscription keeps its own queue of at most `depth` messages (KEEP_LAST): when the callback
// falls behind, the oldest waiting message is dropped and counted, never the newest, and a slow
// subscriber never slows the publisher or its peers down.
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <tuple>
#include <utility>

#include "mavi/runtime/executor.hpp"
#include "mavi/runtime/topic_channel.hpp"

namespace mavi {

template <class T>
class Subscription final : public MessageSink,
                           public std::enable_shared_from_this<Subscription<T>> {
 public:
  using Callback = std::function<void(std::shared_ptr<const T>)>;

  Subscription(std::shared_ptr<TopicChannel> channel, Qos qos, Executor& executor,
               Callback callback)
      : channel_(std::move(channel)),
        qos_(qos),
        executor_(executor),
        callback_(std::move(callback)) {}

  const Qos& qos() const override { return qos_; }
  const std::string& topic() const { return channel_->topic(); }

  // From any thread (the publisher's, or a DDS listener's): queue and wake the executor.
  void deliver(const ErasedMessage& message, bool remote) override {
    bool schedule = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_.size() >= static_cast<std::size_t>(qos_.depth)) {
        pending_.pop_front();
        channel_->count_dropped();
      }
      pending_.emplace_back(message, remote);
      if (!scheduled_) schedule = scheduled_ = true;
    }
    if (schedule) {
      std::weak_ptr<Subscription> self = this->weak_from_this();
      executor_.post([self] {
        if (auto s = self.lock()) s->drain();
      });
    }
  }

 private:
  // On the executor: one callback per queued message, re-posting between messages so that timers
  // and other subscriptions of the executor get their turn.
  void drain() {
    ErasedMessage message;
    bool remote = false;
    bool more = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_.empty()) {
        scheduled_ = false;
        return;
      }
      std::tie(message, remote) = std::move(pending_.front());
      pending_.pop_front();
      more = !pending_.empty();
      scheduled_ = more;
    }
    channel_->count_received(remote);
    callback_(std::static_pointer_cast<const T>(message));
    if (more) {
      std::weak_ptr<Subscription> self = this->weak_from_this();
      executor_.post([self] {
        if (auto s = self.lock()) s->drain();
      });
    }
  }

  std::shared_ptr<TopicChannel> channel_;
  const Qos qos_;
  Executor& executor_;
  const Callback callback_;
  std::mutex mutex_;
  std::deque<std::pair<ErasedMessage, bool>> pending_;  // message, came from DDS
  bool scheduled_ = false;
};

}  // namespace mavi
