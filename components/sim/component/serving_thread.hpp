#pragma once
// The thread that serves a simulated bus: devices answer on their own time, not when an executor
// gets round to it, optionally at a SCHED_FIFO priority (degrading to a warning without the right).
#include <atomic>
#include <thread>

#include "mavi/runtime/logger.hpp"
#include "mavi/sim/bus_line_server.hpp"

namespace mavi::sim {

std::thread start_serving(BusLineServer& server, const std::atomic<bool>& stop,
                          int realtime_priority, const Logger& log);

}  // namespace mavi::sim
