#pragma once
// What makes one OMPL planning run repeatable and quiet (planner.hpp, "Seeding"): for its
// lifetime, a process-wide lock, OMPL's seed generator re-seeded from the request's seed, and
// OMPL's output filtered to warnings and errors (less the re-seeding complaint, which is expected
// here: earlier runs have created RNGs, and they are gone).
#include <cstdint>
#include <mutex>

#include <ompl/util/Console.h>

namespace mavi::planner::detail {

class OmplRunScope {
 public:
  explicit OmplRunScope(std::uint64_t seed);
  ~OmplRunScope();
  OmplRunScope(const OmplRunScope&) = delete;
  OmplRunScope& operator=(const OmplRunScope&) = delete;

 private:
  class Filter : public ompl::msg::OutputHandler {
   public:
    ompl::msg::OutputHandler* next = nullptr;
    void log(const std::string& text, ompl::msg::LogLevel level, const char* filename,
             int line) override;
  };

  std::unique_lock<std::mutex> lock_;
  Filter filter_;
};

// The 32-bit, non-zero seed OMPL takes, from a 64-bit one (SplitMix64's finaliser, so that
// nearby seeds give unrelated streams).
std::uint32_t ompl_seed(std::uint64_t seed);

}  // namespace mavi::planner::detail
