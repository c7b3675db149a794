#pragma once
// The renderer's texture: a function of the world point, so that both cameras see the same one.
// Two octaves of hashed blocks, 2 cm and 8 cm, −40..+40 grey levels around a base colour:
//
//   detail(u, v) = (hash3(⌊50u⌋, ⌊50v⌋, 7) mod 256 + hash3(⌊12.5u⌋, ⌊12.5v⌋, 11) mod 256)·80/510 − 40
//
// Scalar here for the few points that need it (and for the tests); detail8() below computes eight
// at once with SSE2 only (the build's baseline), which is what makes a 640 × 480 pair cheap.
//
// Private to the renderer (components/sim/src); the tests include it to compare the two forms.
#include <emmintrin.h>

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

// Beyond this (m) a texture coordinate takes the scalar path: detail8's block indices are 16-bit.
inline constexpr float kDetail8Range = 600.0f;

// The scalar detail, at any point: coordinates beyond ±1e7 m (a ray grazing an endless floor) are
// clamped first, so that ⌊50u⌋ stays an int32 (NaN counts as −1e7).
inline int detail(double u, double v) {
  const auto clamp = [](double x) { return x < 1e7 ? (x > -1e7 ? x : -1e7) : 1e7; };
  u = clamp(u);
  v = clamp(v);
  const auto fine = hash3(fast_floor(u * 50.0), fast_floor(v * 50.0), 7) & 0xFF;
  const auto coarse = hash3(fast_floor(u * 12.5), fast_floor(v * 12.5), 11) & 0xFF;
  return (static_cast<int>(fine) + static_cast<int>(coarse)) * 80 / 510 - 40;
}

namespace simd {

// Eight 32-bit integers as two registers of 16-bit halves, x = hi·2¹⁶ + lo: SSE2 has no 32-bit
// multiply (pmulld is SSE4.1), but it multiplies eight 16-bit lanes at once, low and high halves.
struct Halves {
  __m128i lo, hi;
};

// x·k mod 2³², from x·k = lo·k_lo + 2¹⁶·(lo·k_hi + hi·k_lo) + 2³²·(…): the low half of lo·k_lo is
// mullo, its high half mulhi (unsigned); the middle terms only matter mod 2¹⁶.
inline Halves times(Halves x, std::uint32_t k) {
  const __m128i k_lo = _mm_set1_epi16(static_cast<short>(k & 0xFFFF));
  const __m128i k_hi = _mm_set1_epi16(static_cast<short>(k >> 16));
  const __m128i middle = _mm_add_epi16(_mm_mullo_epi16(x.lo, k_hi), _mm_mullo_epi16(x.hi, k_lo));
  return {_mm_mullo_epi16(x.lo, k_lo), _mm_add_epi16(_mm_mulhi_epu16(x.lo, k_lo), middle)};
}

inline Halves operator^(Halves a, Halves b) {
  return {_mm_xor_si128(a.lo, b.lo), _mm_xor_si128(a.hi, b.hi)};
}

// x ^ (x >> N) for 0 < N < 16: the low half takes the high half's bottom N bits.
template <int N>
inline Halves xor_shifted(Halves x) {
  const __m128i lo = _mm_or_si128(_mm_srli_epi16(x.lo, N), _mm_slli_epi16(x.hi, 16 - N));
  return {_mm_xor_si128(x.lo, lo), _mm_xor_si128(x.hi, _mm_srli_epi16(x.hi, N))};
}

// An int16 as the 32-bit integer it stands for: the high half is its sign, 0 or 0xFFFF.
inline Halves widen(__m128i x) { return {x, _mm_srai_epi16(x, 15)}; }

// hash3(a, b, c) & 0xFF for eight (a, b) of int16 (and the same c): hash3 step by step, in halves.
// The last step, h ^= h >> 15, is needed in its low byte only: bits 0–7 of h and bits 15–22.
inline __m128i hash3_low_byte(__m128i a, __m128i b, std::int32_t c) {
  const std::uint32_t c_term = static_cast<std::uint32_t>(c) * 0xCB1AB31Fu;
  const Halves c_halves{_mm_set1_epi16(static_cast<short>(c_term & 0xFFFF)),
                        _mm_set1_epi16(static_cast<short>(c_term >> 16))};
  Halves h = times(widen(a), 0x8DA6B343u) ^ times(widen(b), 0xD8163841u) ^ c_halves;
  h = times(xor_shifted<13>(h), 0x5bd1e995u);
  const __m128i bits_15_up = _mm_or_si128(_mm_srli_epi16(h.lo, 15), _mm_slli_epi16(h.hi, 1));
  return _mm_and_si128(_mm_xor_si128(h.lo, bits_15_up), _mm_set1_epi16(0xFF));
}

// ⌊x⌋ of four floats as int32: truncation, minus one where that rounded up (x < 0).
inline __m128i floor_epi32(__m128 x) {
  const __m128i i = _mm_cvttps_epi32(x);
  return _mm_add_epi32(i, _mm_castps_si128(_mm_cmplt_ps(x, _mm_cvtepi32_ps(i))));
}

// (f + c)·80/510 for f + c in 0..510 without a division: ·80/510 = ·8/51, and
// ⌊s·10281 / 2¹⁶⌋ = ⌊s·8/51⌋ for every such s (10281 = ⌈2¹⁶·8/51⌉; the excess, s·3.4e-6, stays
// below the smallest gap to the next integer, 1/51; render_texture_test checks all 511).
inline __m128i times_80_over_510(__m128i s) { return _mm_mulhi_epu16(s, _mm_set1_epi16(10281)); }

// detail(u, v) − for eight points (u0: the first four u, u1 the next four; v likewise), as int16,
// for |u|, |v| < kDetail8Range. ⌊12.5u⌋ = ⌊⌊50u⌋/4⌋ exactly (50u in floating point is 4 × 12.5u, a
// power of two apart), hence the arithmetic shift.
inline __m128i detail8(__m128 u0, __m128 u1, __m128 v0, __m128 v1) {
  const __m128 k50 = _mm_set1_ps(50.0f);
  const __m128i fu = _mm_packs_epi32(floor_epi32(_mm_mul_ps(u0, k50)),
                                     floor_epi32(_mm_mul_ps(u1, k50)));
  const __m128i fv = _mm_packs_epi32(floor_epi32(_mm_mul_ps(v0, k50)),
                                     floor_epi32(_mm_mul_ps(v1, k50)));
  const __m128i fine = hash3_low_byte(fu, fv, 7);
  const __m128i coarse = hash3_low_byte(_mm_srai_epi16(fu, 2), _mm_srai_epi16(fv, 2), 11);
  return _mm_sub_epi16(times_80_over_510(_mm_add_epi16(fine, coarse)), _mm_set1_epi16(40));
}

// Whether all eight coordinates are within detail8's range (false for NaN).
inline bool in_detail8_range(__m128 u0, __m128 u1, __m128 v0, __m128 v1) {
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF));
  const __m128 range = _mm_set1_ps(kDetail8Range);
  const auto inside = [&](__m128 x) { return _mm_cmplt_ps(_mm_and_ps(x, abs_mask), range); };
  const __m128 all = _mm_and_ps(_mm_and_ps(inside(u0), inside(u1)),
                                _mm_and_ps(inside(v0), inside(v1)));
  return _mm_movemask_ps(all) == 0xF;
}

}  // namespace simd
}  // namespace mavi::sim::render
