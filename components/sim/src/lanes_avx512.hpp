#pragma once
// Sixteen float (or int32) lanes, or thirty-two int16, in AVX-512 (F, BW and DQ), under the names
// of lanes_sse2.hpp. Compiled only where the compiler is told to target AVX-512
// (stereo_rows_avx512.cpp) and run only where the CPU has it (stereo_rows.cpp asks).
//
// AVX-512 compares give bit masks; here they are widened back to all-ones lanes (movm), as the
// kernels combine masks with bit operations, and selects are bitwise (ternarylogic 0xCA:
// mask ? a : b per bit). Its reciprocal estimates have 14 bits (SSE2's and AVX2's 12): after the
// Newton step of row_kernels.hpp they differ from those in the last bits, so a pixel's bin or
// texture block may differ in rare cases; the floor and shading passes give the same bits.
//
// packs and unpacks work within each 128-bit quarter, as AVX2's do within halves: pack16(a, b)
// then doubled_low16 gives a's sixteen lanes in order, doubled_high16 b's.
#include <immintrin.h>

#include <cstdint>

namespace mavi::sim::render {

struct Avx512 {
  using F = __m512;
  using I = __m512i;
  static constexpr int kLanes = 16;
  static constexpr bool kMultiply32 = true;

  // Floats.
  static F load(const float* p) { return _mm512_loadu_ps(p); }
  static void store(float* p, F x) { _mm512_storeu_ps(p, x); }
  static F set(float x) { return _mm512_set1_ps(x); }
  static F iota() { return _mm512_set_ps(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0); }
  static F add(F a, F b) { return _mm512_add_ps(a, b); }
  static F sub(F a, F b) { return _mm512_sub_ps(a, b); }
  static F mul(F a, F b) { return _mm512_mul_ps(a, b); }
  static F max(F a, F b) { return _mm512_max_ps(a, b); }
  static F bit_and(F a, F b) { return _mm512_and_ps(a, b); }
  static F bit_or(F a, F b) { return _mm512_or_ps(a, b); }
  static F bit_xor(F a, F b) { return _mm512_xor_ps(a, b); }
  static F lanes(__mmask16 m) { return _mm512_castsi512_ps(_mm512_movm_epi32(m)); }
  static F less(F a, F b) { return lanes(_mm512_cmp_ps_mask(a, b, _CMP_LT_OS)); }
  static F less_equal(F a, F b) { return lanes(_mm512_cmp_ps_mask(a, b, _CMP_LE_OS)); }
  static F greater(F a, F b) { return lanes(_mm512_cmp_ps_mask(a, b, _CMP_GT_OS)); }
  static F ordered(F a) { return lanes(_mm512_cmp_ps_mask(a, a, _CMP_ORD_Q)); }
  static F select(F mask, F a, F b) { return floats(select(bits(mask), bits(a), bits(b))); }
  static F approx_reciprocal(F x) { return _mm512_rcp14_ps(x); }
  static F approx_reciprocal_sqrt(F x) { return _mm512_rsqrt14_ps(x); }
  static bool all(F mask) { return _mm512_movepi32_mask(bits(mask)) == 0xFFFF; }
  static I truncate(F x) { return _mm512_cvttps_epi32(x); }
  static F to_float(I x) { return _mm512_cvtepi32_ps(x); }
  static I bits(F x) { return _mm512_castps_si512(x); }
  static F floats(I x) { return _mm512_castsi512_ps(x); }

  // int32 lanes.
  static I load(const std::int32_t* p) { return _mm512_loadu_si512(p); }
  static I load(const std::uint32_t* p) { return _mm512_loadu_si512(p); }
  static void store(std::int32_t* p, I x) { _mm512_storeu_si512(p, x); }
  static void store(std::uint32_t* p, I x) { _mm512_storeu_si512(p, x); }
  static I set32(std::int32_t x) { return _mm512_set1_epi32(x); }
  static I add32(I a, I b) { return _mm512_add_epi32(a, b); }
  static I equal32(I a, I b) { return _mm512_movm_epi32(_mm512_cmpeq_epi32_mask(a, b)); }
  static I greater32(I a, I b) { return _mm512_movm_epi32(_mm512_cmpgt_epi32_mask(a, b)); }
  template <int N>
  static I shift_left32(I x) {
    return _mm512_slli_epi32(x, N);
  }
  template <int N>
  static I shift_right32(I x) {
    return _mm512_srli_epi32(x, N);
  }
  template <int N>
  static I shift_right_arithmetic32(I x) {
    return _mm512_srai_epi32(x, N);
  }
  static I mul_low32(I a, I b) { return _mm512_mullo_epi32(a, b); }
  static I bit_and(I a, I b) { return _mm512_and_si512(a, b); }
  static I bit_or(I a, I b) { return _mm512_or_si512(a, b); }
  static I bit_xor(I a, I b) { return _mm512_xor_si512(a, b); }
  static I and_not(I a, I b) { return _mm512_andnot_si512(a, b); }  // ~a & b
  static I select(I mask, I a, I b) { return _mm512_ternarylogic_epi32(mask, a, b, 0xCA); }

  // int16 lanes (twice as many).
  static I set16(std::int16_t x) { return _mm512_set1_epi16(x); }
  static I add16(I a, I b) { return _mm512_add_epi16(a, b); }
  static I sub16(I a, I b) { return _mm512_sub_epi16(a, b); }
  static I mul_low16(I a, I b) { return _mm512_mullo_epi16(a, b); }
  static I mul_high_unsigned16(I a, I b) { return _mm512_mulhi_epu16(a, b); }
  static I max16(I a, I b) { return _mm512_max_epi16(a, b); }
  static I equal16(I a, I b) { return _mm512_movm_epi16(_mm512_cmpeq_epi16_mask(a, b)); }
  template <int N>
  static I shift_right_arithmetic16(I x) {
    return _mm512_srai_epi16(x, N);
  }
  template <int N>
  static I shift_right16(I x) {
    return _mm512_srli_epi16(x, N);
  }
  template <int N>
  static I shift_left16(I x) {
    return _mm512_slli_epi16(x, N);
  }
  static I pack16(I a, I b) { return _mm512_packs_epi32(a, b); }
  static I doubled_low16(I x) { return _mm512_unpacklo_epi16(x, x); }
  static I doubled_high16(I x) { return _mm512_unpackhi_epi16(x, x); }
  static I add_saturated_u8(I a, I b) { return _mm512_adds_epu8(a, b); }
  static I sub_saturated_u8(I a, I b) { return _mm512_subs_epu8(a, b); }

  // Sixteen rgbx pixels as 48 bytes of rgb: each 128-bit quarter as SSE2 does it, one after the
  // other.
  static void store_rgb(std::uint8_t* out, I px) {
    const __m128i first = _mm_set_epi32(0, 0x00FFFFFF, 0, 0x00FFFFFF);
    const __m128i second = _mm_set_epi32(0x0000FFFF, static_cast<int>(0xFF000000u), 0x0000FFFF,
                                         static_cast<int>(0xFF000000u));
    const __m128i low = _mm_set_epi32(0, 0, -1, -1);
    const __m128i quarters[4] = {_mm512_extracti32x4_epi32(px, 0), _mm512_extracti32x4_epi32(px, 1),
                                 _mm512_extracti32x4_epi32(px, 2),
                                 _mm512_extracti32x4_epi32(px, 3)};
    for (int q = 0; q < 4; ++q) {
      const __m128i x = quarters[q];
      const __m128i six =
          _mm_or_si128(_mm_and_si128(x, first), _mm_and_si128(_mm_srli_epi64(x, 8), second));
      const __m128i packed =
          _mm_or_si128(_mm_and_si128(six, low), _mm_srli_si128(_mm_andnot_si128(low, six), 2));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 12 * q), packed);
      const std::int32_t last = _mm_cvtsi128_si32(_mm_srli_si128(packed, 8));
      __builtin_memcpy(out + 12 * q + 8, &last, 4);
    }
  }
};

}  // namespace mavi::sim::render
