#include "mavi/planner/distance_transform.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace mavi::planner {
namespace {

TEST(DistanceTransform, MatchesBruteForceOnARandomGrid) {
  const int w = 37, h = 23;
  std::mt19937 rng(3);
  std::vector<std::uint8_t> obstacle(w * h);
  for (auto& o : obstacle) o = rng() % 17 == 0;
  const std::vector<float> d = euclidean_distance_transform(obstacle, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
          if (obstacle[v * w + u]) best = std::min(best, std::hypot(double(x - u), double(y - v)));
      ASSERT_NEAR(d[y * w + x], best, 1e-5) << x << "," << y;
    }
}

TEST(DistanceTransform, NoObstacleIsInfinitelyFar) {
  const std::vector<float> d = euclidean_distance_transform(std::vector<std::uint8_t>(12, 0), 4, 3);
  for (float v : d) EXPECT_TRUE(std::isinf(v));
}

TEST(DistanceTransform, RejectsAMismatchedGrid) {
  EXPECT_THROW(euclidean_distance_transform(std::vector<std::uint8_t>(5, 0), 2, 3),
               std::invalid_argument);
}

}  // namespace
}  // namespace mavi::planner
