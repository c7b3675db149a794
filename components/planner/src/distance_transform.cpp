#include "mavi/planner/distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mavi::planner {
namespace {

// A value larger than any squared distance on a kMaxMapDimension grid, yet finite, so that the
// parabola intersections below stay finite arithmetic.
constexpr double kFar = 1e20;

// One 1-D pass (Felzenszwalb & Huttenlocher 2012, Algorithm 1): d[q] = min_p (q − p)² + f[p],
// the lower envelope of the parabolas rooted at every p. v: roots of the envelope's parabolas,
// z: the boundaries between them.
void envelope_1d(const double* f, double* d, int n, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    // Pop the parabolas the new one hides; z[0] = −∞ ends the loop at the first one.
    double s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    while (s <= z[k]) {
      --k;
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<float> euclidean_distance_transform(const std::vector<std::uint8_t>& obstacle,
                                                int width, int height) {
  if (width <= 0 || height <= 0 || obstacle.size() != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument("euclidean_distance_transform: the grid is not width × height");
  const std::size_t cells = obstacle.size();
  std::vector<double> sq(cells);
  for (std::size_t i = 0; i < cells; ++i) sq[i] = obstacle[i] ? 0.0 : kFar;

  const int n = std::max(width, height);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < width; ++x) {  // columns
    for (int y = 0; y < height; ++y) f[y] = sq[std::size_t(y) * width + x];
    envelope_1d(f.data(), d.data(), height, v.data(), z.data());
    for (int y = 0; y < height; ++y) sq[std::size_t(y) * width + x] = d[y];
  }
  std::vector<float> out(cells);
  for (int y = 0; y < height; ++y) {  // rows
    double* row = sq.data() + std::size_t(y) * width;
    envelope_1d(row, d.data(), width, v.data(), z.data());
    for (int x = 0; x < width; ++x)
      out[std::size_t(y) * width + x] =
          d[x] >= kFar / 2 ? std::numeric_limits<float>::infinity() : float(std::sqrt(d[x]));
  }
  return out;
}

}  // namespace mavi::planner
