#include "mavi/mapping/parallel_for.hpp"

#include <pthread.h>

#include <algorithm>
#include <string>
#include <utility>

namespace mavi::mapping {

ParallelFor::ParallelFor(int threads) {
  for (int i = 1; i < std::max(threads, 1); ++i) {
    workers_.emplace_back([this, i] {
      // Named, or top -H shows it under the process's name, as if the main thread were busy.
      pthread_setname_np(pthread_self(),
                         ("parallel_for_" + std::to_string(i)).substr(0, 15).c_str());
      work(static_cast<std::size_t>(i));
    });
  }
}

ParallelFor::~ParallelFor() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ParallelFor::run_block(std::size_t block) {
  const std::size_t blocks = workers_.size() + 1;
  const std::size_t begin = n_ * block / blocks, end = n_ * (block + 1) / blocks;
  try {
    for (std::size_t i = begin; i < end; ++i) (*body_)(i);
  } catch (...) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
}

void ParallelFor::work(std::size_t block) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    run_block(block);
    {
      std::lock_guard lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

void ParallelFor::run(std::size_t n, const std::function<void(std::size_t)>& body) {
  if (workers_.empty() || n < 2) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    body_ = &body;
    n_ = n;
    pending_ = workers_.size();
    error_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  run_block(0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  body_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

}  // namespace mavi::mapping
