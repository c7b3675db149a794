// The row passes (stereo_rows.hpp): AVX2 and SSE2 give the same bits for any rays, AVX-512 the same
// floor and shading and rays but for its reciprocal estimates' last bits (so the renderer's test
// against its reference, which runs the best the CPU has, covers them all), and the vector
// shading equals the scalar one, out-of-range coordinates included.
#include "stereo_rows.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace mavi::sim::render {
namespace {

constexpr int kWidth = 637;  // not a multiple of the vector step: the tail too

// Bit for bit, NaN included.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

HeadFrame random_head(std::mt19937& rng) {
  // A rotation from three random angles, as head_pose stacks them.
  std::uniform_real_distribution<float> angle(-3.2f, 3.2f);
  const float a = angle(rng), b = angle(rng) / 2, c = angle(rng);
  const float ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b),
              cc = std::cos(c), sc = std::sin(c);
  HeadFrame head;
  const float r[9] = {ca * cb,
                      ca * sb * sc - sa * cc,
                      ca * sb * cc + sa * sc,
                      sa * cb,
                      sa * sb * sc + ca * cc,
                      sa * sb * cc - ca * sc,
                      -sb,
                      cb * sc,
                      cb * cc};
  for (int k = 0; k < 3; ++k) {
    head.r0[k] = r[3 * k];
    head.r1[k] = r[3 * k + 1];
    head.r2[k] = r[3 * k + 2];
  }
  head.focal = 300.0f;
  head.cx = kWidth / 2.0f - 0.5f;
  head.cy = 239.5f;
  head.bins = 8192;
  head.empty_bin = 8192;
  return head;
}

TEST(RowPasses, Avx2GivesTheSameBitsAsSse2) {
  const RowPasses* avx2 = RowPasses::avx2();
  if (!avx2) GTEST_SKIP() << "no AVX2 on this CPU";
  const RowPasses& sse2 = RowPasses::sse2();
  std::mt19937 rng(18);
  std::uniform_real_distribution<float> w_of(-2.0f, 1.5f);
  std::vector<float> w(static_cast<std::size_t>(padded(kWidth)));
  for (int round = 0; round < 200; ++round) {
    const HeadFrame head = random_head(rng);
    // Odd rounds a fisheye's w, some of it NaN (outside the image circle).
    for (float& x : w) x = w_of(rng) < -1.5f ? std::numeric_limits<float>::quiet_NaN() : w_of(rng);
    const float* lens = round % 2 ? w.data() : nullptr;
    const int row = round * 7 % 480;
    RowRays a(kWidth), b(kWidth);
    sse2.trace_rays(head, row, lens, a);
    avx2->trace_rays(head, row, lens, b);
    ASSERT_EQ(a.bin, b.bin);
    ASSERT_TRUE(same_bits(a.dx, b.dx) && same_bits(a.dy, b.dy) && same_bits(a.dz, b.dz));
    ASSERT_TRUE(same_bits(a.slope, b.slope));
    ASSERT_TRUE(same_bits(a.inv_dz, b.inv_dz));
    const EyeFrame eye{3.0f + round * 0.01f, 9.5f, 1.3f, 2.5f};
    RowShades sa(kWidth), sb(kWidth);
    sse2.find_floor(eye, head.empty_bin, a, sa);
    avx2->find_floor(eye, head.empty_bin, a, sb);
    ASSERT_TRUE(same_bits(sa.u, sb.u));
    ASSERT_TRUE(same_bits(sa.v, sb.v));
    ASSERT_EQ(sa.rgb, sb.rgb);
    ASSERT_EQ(sa.shade, sb.shade);
    std::vector<std::uint8_t> pa(3 * kWidth), pb(3 * kWidth);
    sse2.shade_row(sa, kWidth, pa.data());
    avx2->shade_row(sa, kWidth, pb.data());
    ASSERT_EQ(pa, pb) << "round " << round;
  }
}

TEST(RowPasses, Avx512GivesTheSameFloorAndShadingAndNearlyTheSameRays) {
  const RowPasses* avx512 = RowPasses::avx512();
  if (!avx512) GTEST_SKIP() << "no AVX-512 on this CPU";
  const RowPasses& sse2 = RowPasses::sse2();
  std::mt19937 rng(18);
  std::uniform_real_distribution<float> w_of(-2.0f, 1.5f);
  std::vector<float> w(static_cast<std::size_t>(padded(kWidth)));
  std::size_t lanes = 0, other_bins = 0;
  for (int round = 0; round < 200; ++round) {
    const HeadFrame head = random_head(rng);
    for (float& x : w) x = w_of(rng) < -1.5f ? std::numeric_limits<float>::quiet_NaN() : w_of(rng);
    const float* lens = round % 2 ? w.data() : nullptr;
    RowRays a(kWidth), b(kWidth);
    sse2.trace_rays(head, round * 7 % 480, lens, a);
    avx512->trace_rays(head, round * 7 % 480, lens, b);
    ASSERT_TRUE(same_bits(a.dx, b.dx) && same_bits(a.dy, b.dy) && same_bits(a.dz, b.dz));
    for (std::size_t i = 0; i < a.bin.size(); ++i) {
      ++lanes;
      other_bins += a.bin[i] != b.bin[i];
      if (std::isfinite(a.slope[i])) {
        ASSERT_NEAR(a.slope[i], b.slope[i], 1e-5f * (1 + std::fabs(a.slope[i])));
      }
    }
    const EyeFrame eye{3.0f + round * 0.01f, 9.5f, 1.3f, 2.5f};
    RowShades sa(kWidth), sb(kWidth);
    sse2.find_floor(eye, head.empty_bin, a, sa);
    avx512->find_floor(eye, head.empty_bin, a, sb);
    ASSERT_TRUE(same_bits(sa.u, sb.u) && same_bits(sa.v, sb.v));
    ASSERT_EQ(sa.rgb, sb.rgb);
    ASSERT_EQ(sa.shade, sb.shade);
    std::vector<std::uint8_t> pa(3 * kWidth), pb(3 * kWidth);
    sse2.shade_row(sa, kWidth, pa.data());
    avx512->shade_row(sa, kWidth, pb.data());
    ASSERT_EQ(pa, pb) << "round " << round;
  }
  // A bin differs only where the diamond angle falls within a few ulp of a bin's edge.
  EXPECT_LT(static_cast<double>(other_bins) / static_cast<double>(lanes), 1e-3);
}

TEST(RowPasses, VectorShadingEqualsTheScalarShadingEvenBeyondItsRange) {
  std::mt19937 rng(18);
  std::uniform_int_distribution<int> block(-20000, 20000), byte(0, 255), shade(0, 2);
  for (const RowPasses* passes : {&RowPasses::sse2(), RowPasses::avx2(), RowPasses::avx512()}) {
    if (!passes) continue;
    for (int round = 0; round < 50; ++round) {
      RowShades row(kWidth);
      for (std::size_t i = 0; i < row.u.size(); ++i) {
        // A quarter into a 2 cm block, away from its edges in float and in double alike; now and
        // then far out (the scalar path) or NaN.
        row.u[i] = (block(rng) + 0.25f) / 50.0f;
        row.v[i] = (block(rng) + 0.75f) / 50.0f;
        if (i % 97 == 0) row.u[i] = 1e5f;
        if (i % 211 == 0) row.v[i] = std::numeric_limits<float>::quiet_NaN();
        row.rgb[i] = static_cast<std::uint32_t>(byte(rng) | byte(rng) << 8 | byte(rng) << 16);
        row.shade[i] = shade(rng);
      }
      std::vector<std::uint8_t> vector(3 * kWidth), scalar(3 * kWidth);
      passes->shade_row(row, kWidth, vector.data());
      shade_scalar(row, 0, kWidth, scalar.data());
      ASSERT_EQ(vector, scalar) << "round " << round;
    }
  }
}

}  // namespace
}  // namespace mavi::sim::render
