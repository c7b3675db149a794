#pragma once
// The vector passes of a row (stereo_rows.hpp), written once for V = Sse2, Avx2 and Avx512
// (lanes_*.hpp): V::kLanes pixels per step, 2·V::kLanes for the texture, whose hash runs in
// 32-bit lanes where V multiplies those, else in 16-bit halves. Everything here is a member of
// the class template, so that the instantiations, compiled for different instruction sets in
// different files, share no symbol.
//
// Rows are padded to a multiple of 32 pixels (stereo_rows.hpp), enough for any.
#include <cstdint>

#include "render_texture.hpp"
#include "stereo_rows.hpp"

namespace mavi::sim::render {

template <class V>
struct RowKernels {
  using F = typename V::F;
  using I = typename V::I;
  static constexpr int kLanes = V::kLanes;

  // 1/x to about 23 bits: the 12-bit (AVX-512: 14-bit) estimate and one Newton step,
  // r·(2 − x·r) (a division is several times slower, and this is the hot loop).
  static F reciprocal(F x) {
    const F r = V::approx_reciprocal(x);
    return V::mul(r, V::sub(V::set(2.0f), V::mul(x, r)));
  }
  // 1/√x likewise: r·(3 − x·r²)/2.
  static F reciprocal_sqrt(F x) {
    const F r = V::approx_reciprocal_sqrt(x);
    return V::mul(V::mul(V::set(0.5f), r), V::sub(V::set(3.0f), V::mul(V::mul(x, r), r)));
  }
  // ⌊x⌋ as int32: truncation, minus one where that rounded up (x < 0).
  static I floor(F x) {
    const I i = V::truncate(x);
    return V::add32(i, V::bits(V::less(x, V::to_float(i))));
  }

  static void trace_rays(const HeadFrame& head, int row, const float* w, RowRays& rays);
  static void find_floor(const EyeFrame& eye, int empty_bin, const RowRays& rays, RowShades& out);
  static void shade_row(const RowShades& row, int width, std::uint8_t* out);

  // The texture's hash in 16-bit lanes, for SSE2: 32-bit integers as register pairs of 16-bit
  // halves, x = hi·2¹⁶ + lo. SSE2 has no 32-bit multiply (pmulld is SSE4.1), but it multiplies
  // eight 16-bit lanes at once, low and high halves.
  struct Halves {
    I lo, hi;
  };
  // x·k mod 2³², from x·k = lo·k_lo + 2¹⁶·(lo·k_hi + hi·k_lo) + 2³²·(…): the low half of lo·k_lo is
  // mul_low, its high half mul_high (unsigned); the middle terms only matter mod 2¹⁶.
  static Halves times(Halves x, std::uint32_t k) {
    const I k_lo = V::set16(static_cast<std::int16_t>(k & 0xFFFF));
    const I k_hi = V::set16(static_cast<std::int16_t>(k >> 16));
    const I middle = V::add16(V::mul_low16(x.lo, k_hi), V::mul_low16(x.hi, k_lo));
    return {V::mul_low16(x.lo, k_lo), V::add16(V::mul_high_unsigned16(x.lo, k_lo), middle)};
  }
  static Halves exclusive_or(Halves a, Halves b) {
    return {V::bit_xor(a.lo, b.lo), V::bit_xor(a.hi, b.hi)};
  }
  // x ^ (x >> N) for 0 < N < 16: the low half takes the high half's bottom N bits.
  template <int N>
  static Halves xor_shifted(Halves x) {
    const I lo =
        V::bit_or(V::template shift_right16<N>(x.lo), V::template shift_left16<16 - N>(x.hi));
    return {V::bit_xor(x.lo, lo), V::bit_xor(x.hi, V::template shift_right16<N>(x.hi))};
  }
  // An int16 as the 32-bit integer it stands for: the high half is its sign, 0 or 0xFFFF.
  static Halves widen(I x) { return {x, V::template shift_right_arithmetic16<15>(x)}; }
  // hash3(a, b, c) & 0xFF (render_texture.hpp) for int16 lanes a, b and one c: hash3 step by step,
  // in halves. The last step, h ^= h >> 15, is needed in its low byte only: bits 0–7 and 15–22.
  static I hash3_low_byte(I a, I b, std::int32_t c) {
    const std::uint32_t c_term = static_cast<std::uint32_t>(c) * 0xCB1AB31Fu;
    const Halves c_halves{V::set16(static_cast<std::int16_t>(c_term & 0xFFFF)),
                          V::set16(static_cast<std::int16_t>(c_term >> 16))};
    Halves h = exclusive_or(
        exclusive_or(times(widen(a), 0x8DA6B343u), times(widen(b), 0xD8163841u)), c_halves);
    h = times(xor_shifted<13>(h), 0x5bd1e995u);
    const I bits_15_up =
        V::bit_or(V::template shift_right16<15>(h.lo), V::template shift_left16<1>(h.hi));
    return V::bit_and(V::bit_xor(h.lo, bits_15_up), V::set16(0xFF));
  }
  // (f + c)·80/510 for f + c in 0..510 without a division: ·80/510 = ·8/51, and
  // ⌊s·10281 / 2¹⁶⌋ = ⌊s·8/51⌋ for every such s (10281 = ⌈2¹⁶·8/51⌉; the excess, s·3.4e-6, stays
  // below the smallest gap to the next integer, 1/51; render_texture_test checks all 511).
  static I times_80_over_510(I s) { return V::mul_high_unsigned16(s, V::set16(10281)); }
  // detail(u, v) (render_texture.hpp) for 2·kLanes points as int16 (u0: the first kLanes u, u1
  // the next; v likewise), for |u|, |v| < kDetailLanesRange. ⌊12.5u⌋ = ⌊⌊50u⌋/4⌋ exactly (50u in
  // floating point is 4 × 12.5u, a power of two apart), hence the arithmetic shift.
  static I detail(F u0, F u1, F v0, F v1) {
    const F k50 = V::set(50.0f);
    const I fu0 = floor(V::mul(u0, k50)), fu1 = floor(V::mul(u1, k50));
    const I fv0 = floor(V::mul(v0, k50)), fv1 = floor(V::mul(v1, k50));
    I sum;
    if constexpr (V::kMultiply32) {
      // With a 32-bit multiply, hash3 as written, in 32-bit lanes; the sums then as int16.
      sum = V::pack16(octaves32(fu0, fv0), octaves32(fu1, fv1));
    } else {
      const I fu = V::pack16(fu0, fu1), fv = V::pack16(fv0, fv1);
      const I fine = hash3_low_byte(fu, fv, 7);
      const I coarse = hash3_low_byte(V::template shift_right_arithmetic16<2>(fu),
                                      V::template shift_right_arithmetic16<2>(fv), 11);
      sum = V::add16(fine, coarse);
    }
    return V::sub16(times_80_over_510(sum), V::set16(40));
  }
  static I set32(std::uint32_t k) { return V::set32(static_cast<std::int32_t>(k)); }
  // hash3(a, b, c) & 0xFF as written, in int32 lanes (kMultiply32 only).
  static I hash3_low_byte32(I a, I b, std::int32_t c) {
    I h = V::bit_xor(
        V::bit_xor(V::mul_low32(a, set32(0x8DA6B343u)), V::mul_low32(b, set32(0xD8163841u))),
        set32(static_cast<std::uint32_t>(c) * 0xCB1AB31Fu));
    h = V::bit_xor(h, V::template shift_right32<13>(h));
    h = V::mul_low32(h, set32(0x5bd1e995u));
    return V::bit_and(V::bit_xor(h, V::template shift_right32<15>(h)), V::set32(0xFF));
  }
  // The fine and the coarse octave's hashes, added, for int32 block indices (kMultiply32 only).
  static I octaves32(I fu, I fv) {
    return V::add32(hash3_low_byte32(fu, fv, 7),
                    hash3_low_byte32(V::template shift_right_arithmetic32<2>(fu),
                                     V::template shift_right_arithmetic32<2>(fv), 11));
  }
  // Whether coordinates are within detail()'s range (false for NaN): lane by lane, and all
  // 2·kLanes.
  static F in_detail_range(F x) {
    return V::less(V::bit_and(x, V::floats(V::set32(0x7FFFFFFF))), V::set(kDetailLanesRange));
  }
  static bool in_detail_range(F u0, F u1, F v0, F v1) {
    return V::all(V::bit_and(V::bit_and(in_detail_range(u0), in_detail_range(u1)),
                             V::bit_and(in_detail_range(v0), in_detail_range(v1))));
  }
  // A texture offset of 0..40, doubled into both int16 of each 32-bit lane, in every byte.
  static I in_every_byte(I doubled) {
    return V::bit_or(doubled, V::template shift_left32<8>(doubled));
  }
};

template <class V>
void RowKernels<V>::trace_rays(const HeadFrame& head, int row, const float* w, RowRays& rays) {
  // The ray of pixel u: w·R₀ + (cx/f·R₁ − y·R₂) + u·(−R₁/f), the part in brackets the row's.
  const float y = (static_cast<float>(row) - head.cy) / head.focal;
  F start[3], step[3], axis[3];
  for (int k = 0; k < 3; ++k) {
    start[k] = V::set(head.cx / head.focal * head.r1[k] - y * head.r2[k]);
    step[k] = V::set(-head.r1[k] / head.focal);
    axis[k] = V::set(head.r0[k]);
  }
  const F zero = V::set(0.0f), one = V::set(1.0f), two = V::set(2.0f);
  const F abs_mask = V::floats(V::set32(0x7FFFFFFF));
  const F bins_per_quadrant = V::set(static_cast<float>(head.bins / 4));
  const I last_bin = V::set32(head.bins - 1);
  // Raw pointers: the compiler may not assume that a vector store leaves a std::vector's own
  // pointer alone, and would reload it after each.
  std::int32_t* const bins = rays.bin.data();
  float* const slopes = rays.slope.data();
  float *const dxs = rays.dx.data(), *const dys = rays.dy.data(), *const dzs = rays.dz.data();
  float* const inv_dzs = rays.inv_dz.data();
  const int n = static_cast<int>(rays.bin.size());
  for (int i = 0; i < n; i += kLanes) {
    const F u = V::add(V::set(static_cast<float>(i)), V::iota());
    const F wv = w ? V::load(w + i) : one;
    const F seen = V::ordered(wv);  // w is NaN outside a fisheye's image circle
    F d[3];
    for (int c = 0; c < 3; ++c) {
      d[c] = V::add(V::mul(wv, axis[c]), V::add(start[c], V::mul(u, step[c])));
    }
    // The diamond angle (diamond_angle.hpp) without branches: the quadrant plus |dy| or |dx| over
    // |dx| + |dy|, |dx| in the odd quadrants (1 and 3). The bin: the quadrant's first bin plus the
    // fraction's, added as integers so that the fraction keeps its float precision.
    const F ax = V::bit_and(d[0], abs_mask), ay = V::bit_and(d[1], abs_mask);
    const F neg_x = V::less(d[0], zero), neg_y = V::less(d[1], zero);
    const F odd = V::bit_xor(neg_x, neg_y);
    const F quadrant = V::add(V::bit_and(neg_y, two), V::bit_and(odd, one));
    const F sum = V::max(V::add(ax, ay), V::set(1e-30f));
    const F fraction = V::mul(V::select(odd, ax, ay), reciprocal(sum));
    I bin = V::add32(V::truncate(V::mul(fraction, bins_per_quadrant)),
                     V::truncate(V::mul(quadrant, bins_per_quadrant)));
    bin = V::select(V::greater32(bin, last_bin), last_bin, bin);
    // Slope: height per metre of horizontal travel, dz/√(dx² + dy²); a vertical ray, ±1e9.
    const F horizontal2 = V::add(V::mul(ax, ax), V::mul(ay, ay));
    const F vertical = V::less_equal(horizontal2, V::set(1e-18f));
    const F up = V::greater(d[2], zero);
    const F slope = V::select(vertical, V::select(up, V::set(1e9f), V::set(-1e9f)),
                              V::mul(d[2], reciprocal_sqrt(horizontal2)));
    V::store(bins + i, V::select(V::bits(seen), bin, V::set32(head.empty_bin)));
    V::store(slopes + i, V::select(seen, slope, V::set(-1.0f)));
    V::store(dxs + i, d[0]);
    V::store(dys + i, d[1]);
    V::store(dzs + i, d[2]);
    V::store(inv_dzs + i, reciprocal(d[2]));
  }
}

template <class V>
void RowKernels<V>::find_floor(const EyeFrame& eye, int empty_bin, const RowRays& rays,
                               RowShades& out) {
  const F zero = V::set(0.0f), two = V::set(2.0f);
  const F px = V::set(eye.x), py = V::set(eye.y);
  const F below_floor = V::set(-eye.z), to_ceiling = V::set(eye.ceiling - eye.z);
  const I one = V::set32(1), empty = V::set32(empty_bin);
  const I light = V::set32(kFloorLight), dark = V::set32(kFloorDark);
  const I ceiling = V::set32(kCeiling), black = V::set32(static_cast<int>(Shade::kBlack));
  const std::int32_t* const bins = rays.bin.data();
  const float *const dxs = rays.dx.data(), *const dys = rays.dy.data(), *const dzs = rays.dz.data();
  const float* const inv_dzs = rays.inv_dz.data();
  float *const us = out.u.data(), *const vs = out.v.data();
  std::uint32_t* const rgbs = out.rgb.data();
  std::int32_t* const shades = out.shade.data();
  const int n = static_cast<int>(rays.bin.size());
  for (int i = 0; i < n; i += kLanes) {
    const F down = V::less(V::load(dzs + i), zero);
    // The floor (z = 0) going down, else the ceiling (z = H): at t = (plane − z₀)/dz.
    const F t = V::mul(V::select(down, below_floor, to_ceiling), V::load(inv_dzs + i));
    const F fx = V::add(px, V::mul(t, V::load(dxs + i)));
    const F fy = V::add(py, V::mul(t, V::load(dys + i)));
    // 0.5 m floor tiles: dark where ⌊2x⌋ + ⌊2y⌋ is odd.
    const I tile = V::add32(floor(V::mul(fx, two)), floor(V::mul(fy, two)));
    const I floor_rgb = V::select(V::equal32(V::bit_and(tile, one), one), dark, light);
    const I down_i = V::bits(down);
    const I unseen = V::equal32(V::load(bins + i), empty);
    V::store(us + i, V::floats(V::and_not(unseen, V::bits(fx))));
    V::store(vs + i, V::floats(V::and_not(unseen, V::bits(fy))));
    V::store(rgbs + i, V::and_not(unseen, V::select(down_i, floor_rgb, ceiling)));
    // kFull on the floor, kQuarter on the ceiling, kBlack where nothing is seen.
    V::store(shades + i, V::select(unseen, black, V::and_not(down_i, one)));
  }
}

template <class V>
void RowKernels<V>::shade_row(const RowShades& row, int width, std::uint8_t* out) {
  constexpr int kStep = 2 * kLanes;
  const I zero = V::set16(0);
  const float *const us = row.u.data(), *const vs = row.v.data();
  const std::uint32_t* const rgbs = row.rgb.data();
  const std::int32_t* const shades = row.shade.data();
  for (int i = 0; i < width; i += kStep) {
    const int count = width - i < kStep ? width - i : kStep;
    const F u0 = V::load(us + i), u1 = V::load(us + i + kLanes);
    const F v0 = V::load(vs + i), v1 = V::load(vs + i + kLanes);
    if (!in_detail_range(u0, u1, v0, v1)) {
      shade_scalar(row, i, count, out);
      continue;
    }
    I d = detail(u0, u1, v0, v1);
    // The ceiling's texture is a quarter as strong, rounded toward zero as C++ divides.
    const I shade = V::pack16(V::load(shades + i), V::load(shades + i + kLanes));
    const I rounding = V::bit_and(V::template shift_right_arithmetic16<15>(d), V::set16(3));
    const I quarter = V::template shift_right_arithmetic16<2>(V::add16(d, rounding));
    d = V::select(V::equal16(shade, V::set16(1)), quarter, d);
    d = V::and_not(V::equal16(shade, V::set16(2)), d);
    // base + d, clamped to 0..255 per channel: saturating byte arithmetic, adding the positive
    // part and subtracting the negative part, each (0..40) in every byte of its pixel's lane.
    const I plus = V::max16(d, zero), minus = V::max16(V::sub16(zero, d), zero);
    std::uint8_t tail[3 * kStep];
    std::uint8_t* const dst = count == kStep ? out + 3 * i : tail;
    const I low = V::sub_saturated_u8(
        V::add_saturated_u8(V::load(rgbs + i), in_every_byte(V::doubled_low16(plus))),
        in_every_byte(V::doubled_low16(minus)));
    const I high = V::sub_saturated_u8(
        V::add_saturated_u8(V::load(rgbs + i + kLanes), in_every_byte(V::doubled_high16(plus))),
        in_every_byte(V::doubled_high16(minus)));
    V::store_rgb(dst, low);
    V::store_rgb(dst + 3 * kLanes, high);
    if (count < kStep) __builtin_memcpy(out + 3 * i, tail, static_cast<std::size_t>(3 * count));
  }
}

}  // namespace mavi::sim::render
