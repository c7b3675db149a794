// The renderer's vector texture (row_kernels.hpp) against the scalar one (render_texture.hpp) it
// must equal bit for bit: the 16-bit-halves hash, the division by 510, block boundaries and
// negative coordinates; in SSE2 here (row_passes_test.cpp: AVX2 gives the same bits).
#include "render_texture.hpp"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <random>

#include "lanes_sse2.hpp"
#include "row_kernels.hpp"

namespace mavi::sim::render {
namespace {

using Kernels = RowKernels<Sse2>;

std::array<std::int16_t, 8> lanes(__m128i x) {
  std::array<std::int16_t, 8> out;
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.data()), x);
  return out;
}

TEST(RenderTexture, TheMultiplyForTheDivisionBy510IsExactForEverySum) {
  for (int s = 0; s <= 510; s += 8) {
    std::array<std::int16_t, 8> in;
    for (int k = 0; k < 8; ++k) in[k] = static_cast<std::int16_t>(std::min(510, s + k));
    const auto out = lanes(
        Kernels::times_80_over_510(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in.data()))));
    for (int k = 0; k < 8; ++k) ASSERT_EQ(out[k], in[k] * 80 / 510) << "sum " << in[k];
  }
}

TEST(RenderTexture, TheHashInHalvesEqualsTheScalarHash) {
  std::mt19937 rng(18);
  std::uniform_int_distribution<int> any(-32768, 32767);
  for (int round = 0; round < 2000; ++round) {
    std::array<std::int16_t, 8> a, b;
    for (int k = 0; k < 8; ++k) {
      a[k] = static_cast<std::int16_t>(any(rng));
      b[k] = static_cast<std::int16_t>(round < 8 ? (k - 4) * (round + 1) : any(rng));
    }
    for (int c : {7, 11}) {
      const auto out = lanes(
          Kernels::hash3_low_byte(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a.data())),
                                  _mm_loadu_si128(reinterpret_cast<const __m128i*>(b.data())), c));
      for (int k = 0; k < 8; ++k) ASSERT_EQ(out[k], static_cast<int>(hash3(a[k], b[k], c) & 0xFF));
    }
  }
}

TEST(RenderTexture, EightAtATimeEqualsTheScalarDetailWithinItsRange) {
  std::mt19937 rng(18);
  std::uniform_real_distribution<float> near(-3.0f, 3.0f), far(-599.0f, 599.0f);
  for (int round = 0; round < 20000; ++round) {
    std::array<float, 8> u, v;
    for (int k = 0; k < 8; ++k) {
      // Some exactly on 2 cm block boundaries (and their neighbours), some anywhere.
      u[k] = round % 3 == 0 ? std::nextafter(0.02f * static_cast<float>(round % 301 - 150), 0.0f)
                            : (round % 2 ? near(rng) : far(rng));
      v[k] = round % 5 == 0 ? 0.02f * static_cast<float>(k - 4) : near(rng);
    }
    const __m128 u0 = _mm_loadu_ps(u.data()), u1 = _mm_loadu_ps(u.data() + 4);
    const __m128 v0 = _mm_loadu_ps(v.data()), v1 = _mm_loadu_ps(v.data() + 4);
    ASSERT_TRUE(Kernels::in_detail_range(u0, u1, v0, v1));
    const auto out = lanes(Kernels::detail(u0, u1, v0, v1));
    for (int k = 0; k < 8; ++k) {
      // The scalar detail of the same float coordinates, scaled in float as the vector one does.
      const float fu = u[k] * 50.0f, fv = v[k] * 50.0f;
      const auto fine = hash3(fast_floor(fu), fast_floor(fv), 7) & 0xFF;
      const auto coarse = hash3(fast_floor(fu) >> 2, fast_floor(fv) >> 2, 11) & 0xFF;
      ASSERT_EQ(out[k], static_cast<int>(fine + coarse) * 80 / 510 - 40) << u[k] << ", " << v[k];
      // And the double-precision detail agrees but where 50u rounds across an integer.
      if (std::floor(double{u[k]} * 50) == fast_floor(fu) &&
          std::floor(double{v[k]} * 50) == fast_floor(fv)) {
        ASSERT_EQ(out[k], detail(u[k], v[k]));
      }
    }
  }
}

TEST(RenderTexture, OutOfRangeCoordinatesAreRefusedAndClampedInScalar) {
  const __m128 in = _mm_set1_ps(1.0f), out = _mm_set_ps(0, 0, 700.0f, 0);
  const __m128 nan = _mm_set1_ps(std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(Kernels::in_detail_range(in, in, in, in));
  EXPECT_FALSE(Kernels::in_detail_range(in, out, in, in));
  EXPECT_FALSE(Kernels::in_detail_range(in, in, in, nan));
  // The scalar detail takes anything, even NaN and infinity, and stays in its range.
  for (double x : {1e300, -1e300, std::numeric_limits<double>::quiet_NaN(), 1e9}) {
    const int d = detail(x, 2.0);
    EXPECT_GE(d, -40);
    EXPECT_LE(d, 40);
  }
}

}  // namespace
}  // namespace mavi::sim::render
