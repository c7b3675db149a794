#include "serving_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <string>

namespace mavi::sim {

std::thread start_serving(BusLineServer& server, const std::atomic<bool>& stop,
                          int realtime_priority, const Logger& log) {
  return std::thread([&server, &stop, realtime_priority, &log] {
    pthread_setname_np(pthread_self(), "sim_bus");
    if (realtime_priority > 0) {
      sched_param param{};
      param.sched_priority = realtime_priority;
      if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
        log.warn("cannot get SCHED_FIFO priority " + std::to_string(realtime_priority) + ": " +
                 std::strerror(rc) + "; serving with the default scheduler");
      }
    }
    server.run(stop);
  });
}

}  // namespace mavi::sim
