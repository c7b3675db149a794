#pragma once
// Eight float (or int32) lanes, or sixteen int16, in AVX2, under the same names as lanes_sse2.hpp.
// Compiled only where the compiler is told to target AVX2 (stereo_rows_avx2.cpp) and run only
// where the CPU has it (stereo_rows.cpp asks). No FMA: the results equal the SSE2 ones bit for bit.
//
// AVX2's packs and unpacks work within each 128-bit half: pack16(a, b) holds a's lanes 0–3, b's
// 0–3, a's 4–7, b's 4–7; doubled_low16 of that gives a's eight in order, doubled_high16 b's — the
// order the kernels rely on, as with SSE2.
#include <immintrin.h>

#include <cstdint>

namespace mavi::sim::render {

struct Avx2 {
  using F = __m256;
  using I = __m256i;
  static constexpr int kLanes = 8;
  static constexpr bool kMultiply32 = true;  // vpmulld

  // Floats.
  static F load(const float* p) { return _mm256_loadu_ps(p); }
  static void store(float* p, F x) { _mm256_storeu_ps(p, x); }
  static F set(float x) { return _mm256_set1_ps(x); }
  static F iota() { return _mm256_set_ps(7, 6, 5, 4, 3, 2, 1, 0); }
  static F add(F a, F b) { return _mm256_add_ps(a, b); }
  static F sub(F a, F b) { return _mm256_sub_ps(a, b); }
  static F mul(F a, F b) { return _mm256_mul_ps(a, b); }
  static F max(F a, F b) { return _mm256_max_ps(a, b); }
  static F bit_and(F a, F b) { return _mm256_and_ps(a, b); }
  static F bit_xor(F a, F b) { return _mm256_xor_ps(a, b); }
  static F less(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LT_OS); }
  static F less_equal(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LE_OS); }
  static F greater(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GT_OS); }
  static F ordered(F a) { return _mm256_cmp_ps(a, a, _CMP_ORD_Q); }
  static F select(F mask, F a, F b) { return _mm256_blendv_ps(b, a, mask); }
  static F approx_reciprocal(F x) { return _mm256_rcp_ps(x); }
  static F approx_reciprocal_sqrt(F x) { return _mm256_rsqrt_ps(x); }
  static bool all(F mask) { return _mm256_movemask_ps(mask) == 0xFF; }
  static I truncate(F x) { return _mm256_cvttps_epi32(x); }
  static F to_float(I x) { return _mm256_cvtepi32_ps(x); }
  static I bits(F x) { return _mm256_castps_si256(x); }
  static F floats(I x) { return _mm256_castsi256_ps(x); }

  // int32 lanes.
  static I load(const std::int32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const I*>(p)); }
  static I load(const std::uint32_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const I*>(p));
  }
  static void store(std::int32_t* p, I x) { _mm256_storeu_si256(reinterpret_cast<I*>(p), x); }
  static void store(std::uint32_t* p, I x) { _mm256_storeu_si256(reinterpret_cast<I*>(p), x); }
  static I set32(std::int32_t x) { return _mm256_set1_epi32(x); }
  static I add32(I a, I b) { return _mm256_add_epi32(a, b); }
  static I equal32(I a, I b) { return _mm256_cmpeq_epi32(a, b); }
  static I greater32(I a, I b) { return _mm256_cmpgt_epi32(a, b); }
  template <int N>
  static I shift_left32(I x) {
    return _mm256_slli_epi32(x, N);
  }
  template <int N>
  static I shift_right32(I x) {
    return _mm256_srli_epi32(x, N);
  }
  template <int N>
  static I shift_right_arithmetic32(I x) {
    return _mm256_srai_epi32(x, N);
  }
  static I mul_low32(I a, I b) { return _mm256_mullo_epi32(a, b); }
  static I bit_and(I a, I b) { return _mm256_and_si256(a, b); }
  static I bit_or(I a, I b) { return _mm256_or_si256(a, b); }
  static I bit_xor(I a, I b) { return _mm256_xor_si256(a, b); }
  static I and_not(I a, I b) { return _mm256_andnot_si256(a, b); }  // ~a & b
  static I select(I mask, I a, I b) { return _mm256_blendv_epi8(b, a, mask); }

  // int16 lanes (twice as many).
  static I set16(std::int16_t x) { return _mm256_set1_epi16(x); }
  static I add16(I a, I b) { return _mm256_add_epi16(a, b); }
  static I sub16(I a, I b) { return _mm256_sub_epi16(a, b); }
  static I mul_low16(I a, I b) { return _mm256_mullo_epi16(a, b); }
  static I mul_high_unsigned16(I a, I b) { return _mm256_mulhi_epu16(a, b); }
  static I max16(I a, I b) { return _mm256_max_epi16(a, b); }
  static I equal16(I a, I b) { return _mm256_cmpeq_epi16(a, b); }
  template <int N>
  static I shift_right_arithmetic16(I x) {
    return _mm256_srai_epi16(x, N);
  }
  template <int N>
  static I shift_right16(I x) {
    return _mm256_srli_epi16(x, N);
  }
  template <int N>
  static I shift_left16(I x) {
    return _mm256_slli_epi16(x, N);
  }
  static I pack16(I a, I b) { return _mm256_packs_epi32(a, b); }
  static I doubled_low16(I x) { return _mm256_unpacklo_epi16(x, x); }
  static I doubled_high16(I x) { return _mm256_unpackhi_epi16(x, x); }
  static I add_saturated_u8(I a, I b) { return _mm256_adds_epu8(a, b); }
  static I sub_saturated_u8(I a, I b) { return _mm256_subs_epu8(a, b); }

  // Eight rgbx pixels as 24 bytes of rgb: within each 128-bit half as SSE2 does it, then the
  // halves one after the other.
  static void store_rgb(std::uint8_t* out, I px) {
    const I first = _mm256_set1_epi64x(0x0000000000FFFFFF);
    const I second = _mm256_set1_epi64x(0x0000FFFFFF000000);
    const I six = _mm256_or_si256(_mm256_and_si256(px, first),
                                  _mm256_and_si256(_mm256_srli_epi64(px, 8), second));
    const I low = _mm256_set_epi64x(0, -1, 0, -1);
    const I packed = _mm256_or_si256(_mm256_and_si256(six, low),
                                     _mm256_srli_si256(_mm256_andnot_si256(low, six), 2));
    const __m128i lo = _mm256_castsi256_si128(packed), hi = _mm256_extracti128_si256(packed, 1);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out), lo);
    const std::int32_t lo_last = _mm_cvtsi128_si32(_mm_srli_si128(lo, 8));
    __builtin_memcpy(out + 8, &lo_last, 4);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 12), hi);
    const std::int32_t hi_last = _mm_cvtsi128_si32(_mm_srli_si128(hi, 8));
    __builtin_memcpy(out + 20, &hi_last, 4);
  }
};

}  // namespace mavi::sim::render
