#pragma once
// A synthetic camera-like rgb8 picture for codec tests, seeded: what a camera indoors sees (a wall
// shaded from top to bottom, a tiled floor in perspective-free stripes, a few flat-coloured
// objects with hard edges) plus sensor noise of a few levels. It has the mix a JPEG quality bound
// must hold on: flat areas, smooth gradients, sharp colour edges and fine noise. Pure noise would
// be the codec's worst case and nothing like a picture.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace mavi::codec::testing {

inline std::vector<std::uint8_t> test_picture(int width, int height, std::uint32_t seed,
                                              int noise_levels = 1) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-noise_levels, noise_levels);
  std::uniform_int_distribution<int> pos_x(0, std::max(0, width - 1));
  std::uniform_int_distribution<int> pos_y(0, std::max(0, height - 1));
  std::uniform_int_distribution<int> colour(30, 225);
  struct Box {
    int x0, y0, x1, y1;
    std::uint8_t c[3];
  };
  std::vector<Box> boxes;
  for (int i = 0; i < 6; ++i) {
    Box b{};
    b.x0 = pos_x(rng);
    b.y0 = pos_y(rng);
    b.x1 = std::min(width, b.x0 + 1 + width / 5);
    b.y1 = std::min(height, b.y0 + 1 + height / 4);
    for (auto& c : b.c) c = static_cast<std::uint8_t>(colour(rng));
    boxes.push_back(b);
  }
  const int horizon = height * 3 / 5;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width) * height * 3);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double c[3];
      if (v < horizon) {  // the wall: warm white, darker towards the ceiling
        const double shade = 150 + 70.0 * v / std::max(1, horizon);
        c[0] = shade;
        c[1] = shade * 0.95;
        c[2] = shade * 0.85;
      } else {  // the floor: wooden boards, a stripe pattern with grain
        const double grain = 12 * std::sin(u * 0.35 + 3 * std::sin(v * 0.05));
        const bool seam = (u % 48) < 2;
        c[0] = (seam ? 70 : 140) + grain;
        c[1] = (seam ? 45 : 95) + grain * 0.7;
        c[2] = (seam ? 30 : 60) + grain * 0.4;
      }
      for (const Box& b : boxes) {
        if (u >= b.x0 && u < b.x1 && v >= b.y0 && v < b.y1)
          for (int k = 0; k < 3; ++k) c[k] = b.c[k];
      }
      std::uint8_t* px = &rgb[(static_cast<std::size_t>(v) * width + u) * 3];
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<std::uint8_t>(std::clamp(std::lround(c[k]) + noise(rng), 0L, 255L));
    }
  }
  return rgb;
}

// Mean absolute difference per channel sample, in levels (0..255).
inline double mean_abs_diff(const std::vector<std::uint8_t>& a,
                            const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) return 255;
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] > b[i] ? a[i] - b[i] : b[i] - a[i];
  return static_cast<double>(sum) / static_cast<double>(a.size());
}

}  // namespace mavi::codec::testing
