#pragma once
// The renderer's texture: a function of the world point, so that both cameras see the same one.
// Two octaves of hashed blocks, 2 cm and 8 cm, −40..+40 grey levels around a base colour:
//
//   detail(u, v) = (hash3(⌊50u⌋, ⌊50v⌋, 7) mod 256 + hash3(⌊12.5u⌋, ⌊12.5v⌋, 11) mod 256)·80/510 −
//   40
//
// Scalar here, for the few points that need it and for the tests; row_kernels.hpp computes it for
// 8, 16 or 32 points at once, which is what makes a 640 × 480 pair cheap.
//
// Private to the renderer (components/sim/src); the tests include it to compare the two forms.
#include <cstdint>

namespace mavi::sim::render {

// A hash of integer coordinates to 32 bits (Squirrel-style integer noise); textures use its low
// byte.
inline std::uint32_t hash3(std::int32_t a, std::int32_t b, std::int32_t c) {
  std::uint32_t h = static_cast<std::uint32_t>(a) * 0x8DA6B343u ^
                    static_cast<std::uint32_t>(b) * 0xD8163841u ^
                    static_cast<std::uint32_t>(c) * 0xCB1AB31Fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return h;
}

// floor() without the library call (the build does not assume SSE4.1's roundsd).
inline std::int32_t fast_floor(double x) {
  const auto i = static_cast<std::int32_t>(x);
  return i - (x < i);
}

// Beyond this (m) a texture coordinate takes the scalar path: the vector detail's block indices
// are 16-bit.
inline constexpr float kDetailLanesRange = 600.0f;

// The scalar detail, at any point: coordinates beyond ±1e7 m (a ray grazing an endless floor) are
// clamped first, so that ⌊50u⌋ stays an int32 (NaN counts as 1e7).
inline int detail(double u, double v) {
  const auto clamp = [](double x) { return x < 1e7 ? (x > -1e7 ? x : -1e7) : 1e7; };
  u = clamp(u);
  v = clamp(v);
  const auto fine = hash3(fast_floor(u * 50.0), fast_floor(v * 50.0), 7) & 0xFF;
  const auto coarse = hash3(fast_floor(u * 12.5), fast_floor(v * 12.5), 11) & 0xFF;
  return (static_cast<int>(fine) + static_cast<int>(coarse)) * 80 / 510 - 40;
}

}  // namespace mavi::sim::render
