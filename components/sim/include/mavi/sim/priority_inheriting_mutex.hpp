#pragma once
// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), for data that the simulator's
// real-time serving thread shares with threads at normal priority (the cameras, the lidar, the
// ground truth). With a plain std::mutex, a normal thread preempted by a busy loop while it holds
// the lock keeps the real-time thread waiting for as long as the scheduler lets the busy loop run:
// priority inversion, and the bus's replies come late. With inheritance, the holder runs at the
// waiter's priority until it unlocks. Meets Lockable, so std::lock_guard and std::unique_lock
// work with it.
#include <pthread.h>

#include <stdexcept>

namespace mavi::sim {

class PriorityInheritingMutex {
 public:
  PriorityInheritingMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    const int rc = pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT) ||
                   pthread_mutex_init(&mutex_, &attr);
    pthread_mutexattr_destroy(&attr);
    if (rc != 0) throw std::runtime_error("cannot create a priority-inheriting mutex");
  }
  ~PriorityInheritingMutex() { pthread_mutex_destroy(&mutex_); }
  PriorityInheritingMutex(const PriorityInheritingMutex&) = delete;
  PriorityInheritingMutex& operator=(const PriorityInheritingMutex&) = delete;

  void lock() { pthread_mutex_lock(&mutex_); }
  bool try_lock() { return pthread_mutex_trylock(&mutex_) == 0; }
  void unlock() { pthread_mutex_unlock(&mutex_); }

 private:
  pthread_mutex_t mutex_;
};

}  // namespace mavi::sim
