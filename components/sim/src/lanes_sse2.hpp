#pragma once
// Four float (or int32) lanes, or eight int16, in SSE2 — the build's baseline — under the names
// the row kernels (row_kernels.hpp) are written against; lanes_avx2.hpp has the same for eight.
// Only what those kernels use.
#include <emmintrin.h>

#include <cstdint>

namespace mavi::sim::render {

struct Sse2 {
  using F = __m128;
  using I = __m128i;
  static constexpr int kLanes = 4;
  static constexpr bool kMultiply32 = false;  // pmulld is SSE4.1: the hash runs in 16-bit halves

  // Floats.
  static F load(const float* p) { return _mm_loadu_ps(p); }
  static void store(float* p, F x) { _mm_storeu_ps(p, x); }
  static F set(float x) { return _mm_set1_ps(x); }
  static F iota() { return _mm_set_ps(3, 2, 1, 0); }  // 0, 1, 2, 3
  static F add(F a, F b) { return _mm_add_ps(a, b); }
  static F sub(F a, F b) { return _mm_sub_ps(a, b); }
  static F mul(F a, F b) { return _mm_mul_ps(a, b); }
  static F max(F a, F b) { return _mm_max_ps(a, b); }
  static F bit_and(F a, F b) { return _mm_and_ps(a, b); }
  static F bit_xor(F a, F b) { return _mm_xor_ps(a, b); }
  static F less(F a, F b) { return _mm_cmplt_ps(a, b); }
  static F less_equal(F a, F b) { return _mm_cmple_ps(a, b); }
  static F greater(F a, F b) { return _mm_cmpgt_ps(a, b); }
  static F ordered(F a) { return _mm_cmpord_ps(a, a); }  // all ones but where NaN
  static F select(F mask, F a, F b) {
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
  }
  static F approx_reciprocal(F x) { return _mm_rcp_ps(x); }
  static F approx_reciprocal_sqrt(F x) { return _mm_rsqrt_ps(x); }
  static bool all(F mask) { return _mm_movemask_ps(mask) == 0xF; }
  static I truncate(F x) { return _mm_cvttps_epi32(x); }
  static F to_float(I x) { return _mm_cvtepi32_ps(x); }
  static I bits(F x) { return _mm_castps_si128(x); }
  static F floats(I x) { return _mm_castsi128_ps(x); }

  // int32 lanes.
  static I load(const std::int32_t* p) { return _mm_loadu_si128(reinterpret_cast<const I*>(p)); }
  static I load(const std::uint32_t* p) { return _mm_loadu_si128(reinterpret_cast<const I*>(p)); }
  static void store(std::int32_t* p, I x) { _mm_storeu_si128(reinterpret_cast<I*>(p), x); }
  static void store(std::uint32_t* p, I x) { _mm_storeu_si128(reinterpret_cast<I*>(p), x); }
  static I set32(std::int32_t x) { return _mm_set1_epi32(x); }
  static I add32(I a, I b) { return _mm_add_epi32(a, b); }
  static I equal32(I a, I b) { return _mm_cmpeq_epi32(a, b); }
  static I greater32(I a, I b) { return _mm_cmpgt_epi32(a, b); }
  template <int N>
  static I shift_left32(I x) {
    return _mm_slli_epi32(x, N);
  }
  static I bit_and(I a, I b) { return _mm_and_si128(a, b); }
  static I bit_or(I a, I b) { return _mm_or_si128(a, b); }
  static I bit_xor(I a, I b) { return _mm_xor_si128(a, b); }
  static I and_not(I a, I b) { return _mm_andnot_si128(a, b); }  // ~a & b
  static I select(I mask, I a, I b) {
    return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
  }

  // int16 lanes (twice as many).
  static I set16(std::int16_t x) { return _mm_set1_epi16(x); }
  static I add16(I a, I b) { return _mm_add_epi16(a, b); }
  static I sub16(I a, I b) { return _mm_sub_epi16(a, b); }
  static I mul_low16(I a, I b) { return _mm_mullo_epi16(a, b); }
  static I mul_high_unsigned16(I a, I b) { return _mm_mulhi_epu16(a, b); }
  static I max16(I a, I b) { return _mm_max_epi16(a, b); }
  static I equal16(I a, I b) { return _mm_cmpeq_epi16(a, b); }
  template <int N>
  static I shift_right_arithmetic16(I x) {
    return _mm_srai_epi16(x, N);
  }
  template <int N>
  static I shift_right16(I x) {
    return _mm_srli_epi16(x, N);
  }
  template <int N>
  static I shift_left16(I x) {
    return _mm_slli_epi16(x, N);
  }
  // Two registers of int32 as one of int16, saturated: lanes of a, then of b (per 128-bit half).
  static I pack16(I a, I b) { return _mm_packs_epi32(a, b); }
  // Each int16 of the lanes pack16 took from a (low) or b (high), twice, as an int32.
  static I doubled_low16(I x) { return _mm_unpacklo_epi16(x, x); }
  static I doubled_high16(I x) { return _mm_unpackhi_epi16(x, x); }
  static I add_saturated_u8(I a, I b) { return _mm_adds_epu8(a, b); }
  static I sub_saturated_u8(I a, I b) { return _mm_subs_epu8(a, b); }

  // kLanes rgbx pixels (32-bit lanes) as 3·kLanes bytes of rgb: in each 64-bit half the second
  // pixel moves down by a byte, next to the first; then the upper half moves down by two bytes.
  static void store_rgb(std::uint8_t* out, I px) {
    const I first = _mm_set_epi32(0, 0x00FFFFFF, 0, 0x00FFFFFF);
    const I second = _mm_set_epi32(0x0000FFFF, static_cast<int>(0xFF000000u), 0x0000FFFF,
                                   static_cast<int>(0xFF000000u));
    const I six =
        _mm_or_si128(_mm_and_si128(px, first), _mm_and_si128(_mm_srli_epi64(px, 8), second));
    const I low = _mm_set_epi32(0, 0, -1, -1);
    const I packed =
        _mm_or_si128(_mm_and_si128(six, low), _mm_srli_si128(_mm_andnot_si128(low, six), 2));
    _mm_storel_epi64(reinterpret_cast<I*>(out), packed);
    const std::int32_t last = _mm_cvtsi128_si32(_mm_srli_si128(packed, 8));
    __builtin_memcpy(out + 8, &last, 4);
  }
};

}  // namespace mavi::sim::render
