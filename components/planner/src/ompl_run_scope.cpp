#include "ompl_run_scope.hpp"

#include <string>

#include <ompl/util/RandomNumbers.h>

namespace mavi::planner::detail {
namespace {

std::mutex& run_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

std::uint32_t ompl_seed(std::uint64_t seed) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  const auto folded = std::uint32_t(z ^ (z >> 32));
  return folded != 0 ? folded : 1;  // OMPL refuses 0
}

void OmplRunScope::Filter::log(const std::string& text, ompl::msg::LogLevel level,
                               const char* filename, int line) {
  if (level < ompl::msg::LOG_WARN || !next) return;
  if (text.find("Random number generation already started") != std::string::npos) return;
  next->log(text, level, filename, line);
}

OmplRunScope::OmplRunScope(std::uint64_t seed) : lock_(run_mutex()) {
  filter_.next = ompl::msg::getOutputHandler();
  ompl::msg::useOutputHandler(&filter_);
  ompl::RNG::setSeed(ompl_seed(seed));
}

OmplRunScope::~OmplRunScope() { ompl::msg::useOutputHandler(filter_.next); }

}  // namespace mavi::planner::detail
