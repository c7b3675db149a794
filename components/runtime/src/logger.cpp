#include "mavi/runtime/logger.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace mavi {
namespace {

std::atomic<int> g_threshold{static_cast<int>(LogLevel::kInfo)};
std::mutex g_output_mutex;

const char* level_tag(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}

}  // namespace

void Logger::write(LogLevel level, std::string_view message) const {
  if (static_cast<int>(level) < g_threshold.load(std::memory_order_relaxed)) return;
  std::lock_guard<std::mutex> lock(g_output_mutex);
  std::fprintf(stderr, "[%s] [%s] %.*s\n", level_tag(level), name_.c_str(),
               static_cast<int>(message.size()), message.data());
}

void Logger::set_threshold(LogLevel level) { g_threshold.store(static_cast<int>(level)); }
LogLevel Logger::threshold() { return static_cast<LogLevel>(g_threshold.load()); }

}  // namespace mavi
