#pragma once
// A fixed set of worker threads that run an index range split into contiguous blocks, one block
// per thread: which thread runs an index depends only on the range and the thread count, so that
// work whose randomness is seeded per index is repeatable.
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mavi::mapping {

class ParallelFor {
 public:
  explicit ParallelFor(int threads);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls body(i) for every i in [0, n); returns when all are done. The caller runs block 0.
  // An exception in a body is rethrown here (the first one) after every block has ended.
  void run(std::size_t n, const std::function<void(std::size_t)>& body);

 private:
  void work(std::size_t block);
  void run_block(std::size_t block);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0, generation_ = 0, pending_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace mavi::mapping
