#include "mavi/runtime/executor.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace mavi {

Executor::Executor(std::string name, std::shared_ptr<Clock> clock, ThreadSettings settings)
    : name_(std::move(name)),
      clock_(std::move(clock)),
      settings_(settings),
      log_("executor/" + name_) {
  clock_->add_waiter(&mutex_, &cv_);
}

Executor::~Executor() {
  stop();
  // Destroyed by its own thread (a callback deleting its executor): joining would deadlock.
  if (thread_.joinable()) thread_.detach();
  clock_->remove_waiter(&mutex_, &cv_);
}

void Executor::post(std::function<void()> work) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    queue_.push_back(std::move(work));
  }
  cv_.notify_one();
}

std::shared_ptr<Timer> Executor::add_timer(Duration period, std::function<void()> callback) {
  auto timer = std::make_shared<Timer>(period, std::move(callback));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (thread_.joinable()) timer->arm(clock_->now());
    timers_.push_back(timer);
    wake_ = true;
  }
  cv_.notify_one();
  return timer;
}

std::vector<std::shared_ptr<Timer>> Executor::timers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timers_;
}

void Executor::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (thread_.joinable()) return;
  stopping_ = false;
  const Time now = clock_->now();
  for (auto& t : timers_) t->arm(now);
  thread_ = std::thread([this] { run(); });
}

void Executor::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  // From one of our own callbacks: the loop ends when the callback returns; a later stop() or the
  // destructor, from another thread, joins.
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

Time Executor::earliest_deadline() const {
  Time earliest = Time::max();
  for (const auto& t : timers_) {
    if (!t->cancelled() && t->armed()) earliest = std::min(earliest, t->next_deadline());
  }
  return earliest;
}

std::size_t Executor::fire_due_timers(std::unique_lock<std::mutex>& lock) {
  const bool simulated = clock_->kind() == Clock::Kind::kSimulated;
  std::size_t fired = 0;
  // Bounded so that a zero-cost timer on a simulated clock stepped far ahead cannot loop forever
  // without letting queued work in; the outer loop comes back for the rest.
  for (std::size_t guard = 0; guard < 10000 && !stopping_; ++guard) {
    timers_.erase(std::remove_if(timers_.begin(), timers_.end(),
                                 [](const auto& t) { return t->cancelled(); }),
                  timers_.end());
    const Time now = clock_->now();
    std::shared_ptr<Timer> due;
    for (const auto& t : timers_) {
      if (t->armed() && t->next_deadline() <= now &&
          (!due || t->next_deadline() < due->next_deadline())) {
        due = t;
      }
    }
    if (!due) break;
    lock.unlock();
    due->fire(
        now, [this] { return clock_->now(); }, simulated);
    lock.lock();
    ++fired;
  }
  return fired;
}

std::size_t Executor::spin_some() {
  std::unique_lock<std::mutex> lock(mutex_);
  const Time now = clock_->now();
  for (auto& t : timers_) t->arm(now);
  std::size_t ran = 0;
  for (;;) {
    const std::size_t fired = fire_due_timers(lock);
    ran += fired;
    if (queue_.empty()) {
      if (fired == 0) break;
      continue;
    }
    auto work = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    work();
    lock.lock();
    ++ran;
  }
  return ran;
}

void Executor::run() {
  apply_thread_settings();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    fire_due_timers(lock);
    if (stopping_) break;
    if (!queue_.empty()) {
      auto work = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      work();
      lock.lock();
      continue;
    }
    wake_ = false;
    clock_->wait_until(lock, cv_, earliest_deadline(),
                       [this] { return stopping_ || wake_ || !queue_.empty(); });
  }
}

void Executor::apply_thread_settings() {
  pthread_setname_np(pthread_self(), name_.substr(0, 15).c_str());
  if (settings_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(settings_.cpu, &set);
    if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set); rc != 0) {
      log_.warn(str("cannot pin thread to CPU ", settings_.cpu, ": ", std::strerror(rc),
                    "; running unpinned"));
    }
  }
  if (settings_.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = std::clamp(settings_.realtime_priority, 1, 99);
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
      log_.warn(str("cannot get SCHED_FIFO priority ", param.sched_priority, ": ",
                    std::strerror(rc), "; running with the default scheduler"));
    }
  }
  if (settings_.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    log_.warn(str("cannot lock memory (mlockall): ", std::strerror(errno),
                  "; page faults may add latency"));
  }
}

}  // namespace mavi
