#include "stereo_rows.hpp"

#include <emmintrin.h>

#include <algorithm>
#include <cstring>

#include "render_texture.hpp"

namespace mavi::sim::render {
namespace {

constexpr std::uint32_t rgb(int r, int g, int b) {
  return static_cast<std::uint32_t>(r) | static_cast<std::uint32_t>(g) << 8 |
         static_cast<std::uint32_t>(b) << 16;
}
// The floor: 0.5 m tiles, light and dark; the ceiling: off-white.
constexpr std::uint32_t kFloorLight = rgb(160, 130, 95), kFloorDark = rgb(120, 95, 70);
constexpr std::uint32_t kCeiling = rgb(235, 235, 230);

inline __m128 select(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}
inline __m128i select(__m128i mask, __m128i a, __m128i b) {
  return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
}

// 1/x to about 23 bits: rcpps' 12 bits and one Newton step, r·(2 − x·r) (divps is several
// times slower, and this is the hot loop).
inline __m128 reciprocal(__m128 x) {
  const __m128 r = _mm_rcp_ps(x);
  return _mm_mul_ps(r, _mm_sub_ps(_mm_set1_ps(2.0f), _mm_mul_ps(x, r)));
}
// 1/√x likewise: rsqrtps and r·(3 − x·r²)/2.
inline __m128 reciprocal_sqrt(__m128 x) {
  const __m128 r = _mm_rsqrt_ps(x);
  return _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(0.5f), r),
                    _mm_sub_ps(_mm_set1_ps(3.0f), _mm_mul_ps(_mm_mul_ps(x, r), r)));
}

// Four rgbx pixels (32-bit lanes) as twelve bytes of rgb: in each 64-bit half the second pixel
// moves down by a byte, next to the first; then the upper half moves down by two bytes.
inline void store_rgb4(__m128i px, std::uint8_t* out) {
  const __m128i first = _mm_set_epi32(0, 0x00FFFFFF, 0, 0x00FFFFFF);
  const __m128i second = _mm_set_epi32(0x0000FFFF, static_cast<int>(0xFF000000u), 0x0000FFFF,
                                       static_cast<int>(0xFF000000u));
  const __m128i six = _mm_or_si128(_mm_and_si128(px, first),
                                   _mm_and_si128(_mm_srli_epi64(px, 8), second));
  const __m128i low = _mm_set_epi32(0, 0, -1, -1);
  const __m128i packed =
      _mm_or_si128(_mm_and_si128(six, low), _mm_srli_si128(_mm_andnot_si128(low, six), 2));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), packed);
  const int last = _mm_cvtsi128_si32(_mm_srli_si128(packed, 8));
  std::memcpy(out + 8, &last, 4);
}

// A texture offset of 0..40 in every byte of each pixel's 32-bit lane (four pixels).
inline __m128i in_every_byte(__m128i offsets16) {
  const __m128i twice = _mm_unpacklo_epi16(offsets16, offsets16);
  return _mm_or_si128(twice, _mm_slli_epi32(twice, 8));
}

// Eight pixels, the scalar way: for texture coordinates beyond detail8's range.
void shade_scalar(const RowShades& row, int first, int count, std::uint8_t* out) {
  for (int i = first; i < first + count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto shade = static_cast<Shade>(row.shade[k]);
    int d = detail(row.u[k], row.v[k]);
    if (shade == Shade::kQuarter) d /= 4;
    if (shade == Shade::kBlack) d = 0;
    for (int c = 0; c < 3; ++c) {
      const int base = static_cast<int>(row.rgb[k] >> (8 * c) & 0xFF);
      out[3 * k + c] = static_cast<std::uint8_t>(std::clamp(base + d, 0, 255));
    }
  }
}

}  // namespace

int padded(int width) { return (width + 7) / 8 * 8; }

RowRays::RowRays(int width)
    : bin(static_cast<std::size_t>(padded(width))),
      slope(bin.size()),
      dx(bin.size()),
      dy(bin.size()),
      dz(bin.size()),
      inv_dz(bin.size()) {}

RowShades::RowShades(int width)
    : u(static_cast<std::size_t>(padded(width))), v(u.size()), rgb(u.size()), shade(u.size()) {}

// Raw pointers below: the compiler may not assume that a vector store leaves a std::vector's own
// pointer alone, and would reload it after each.

void trace_rays(const HeadFrame& head, int row, const float* w, RowRays& rays) {
  // The ray of pixel u: w·R₀ + (cx/f·R₁ − y·R₂) + u·(−R₁/f), the part in brackets the row's.
  const float y = (static_cast<float>(row) - head.cy) / head.focal;
  __m128 start[3], step[3], axis[3];
  for (int k = 0; k < 3; ++k) {
    start[k] = _mm_set1_ps(head.cx / head.focal * head.r1[k] - y * head.r2[k]);
    step[k] = _mm_set1_ps(-head.r1[k] / head.focal);
    axis[k] = _mm_set1_ps(head.r0[k]);
  }
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f), two = _mm_set1_ps(2.0f);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF));
  const __m128 bins_per_quadrant = _mm_set1_ps(static_cast<float>(head.bins / 4));
  const __m128i last_bin = _mm_set1_epi32(head.bins - 1);
  std::int32_t* const bins = rays.bin.data();
  float* const slopes = rays.slope.data();
  float *const dxs = rays.dx.data(), *const dys = rays.dy.data(), *const dzs = rays.dz.data();
  float* const inv_dzs = rays.inv_dz.data();
  const int n = static_cast<int>(rays.bin.size());
  for (int i = 0; i < n; i += 4) {
    const __m128 u = _mm_add_ps(_mm_set1_ps(static_cast<float>(i)), _mm_set_ps(3, 2, 1, 0));
    const __m128 wv = w ? _mm_loadu_ps(w + i) : one;
    const __m128 seen = _mm_cmpord_ps(wv, wv);  // w is NaN outside a fisheye's image circle
    __m128 d[3];
    for (int c = 0; c < 3; ++c) {
      d[c] = _mm_add_ps(_mm_mul_ps(wv, axis[c]), _mm_add_ps(start[c], _mm_mul_ps(u, step[c])));
    }
    // The diamond angle (diamond_angle.hpp) without branches: the quadrant plus |dy| or |dx| over
    // |dx| + |dy|, |dx| in the odd quadrants (1 and 3). The bin: the quadrant's first bin plus the
    // fraction's, added as integers so that the fraction keeps its float precision.
    const __m128 ax = _mm_and_ps(d[0], abs_mask), ay = _mm_and_ps(d[1], abs_mask);
    const __m128 neg_x = _mm_cmplt_ps(d[0], zero), neg_y = _mm_cmplt_ps(d[1], zero);
    const __m128 odd = _mm_xor_ps(neg_x, neg_y);
    const __m128 quadrant = _mm_add_ps(_mm_and_ps(neg_y, two), _mm_and_ps(odd, one));
    const __m128 sum = _mm_max_ps(_mm_add_ps(ax, ay), _mm_set1_ps(1e-30f));
    const __m128 fraction = _mm_mul_ps(select(odd, ax, ay), reciprocal(sum));
    __m128i bin = _mm_add_epi32(_mm_cvttps_epi32(_mm_mul_ps(fraction, bins_per_quadrant)),
                                _mm_cvttps_epi32(_mm_mul_ps(quadrant, bins_per_quadrant)));
    bin = select(_mm_cmpgt_epi32(bin, last_bin), last_bin, bin);
    // Slope: height per metre of horizontal travel, dz/√(dx² + dy²); a vertical ray, ±1e9.
    const __m128 horizontal2 = _mm_add_ps(_mm_mul_ps(ax, ax), _mm_mul_ps(ay, ay));
    const __m128 vertical = _mm_cmple_ps(horizontal2, _mm_set1_ps(1e-18f));
    const __m128 up = _mm_cmpgt_ps(d[2], zero);
    const __m128 slope = select(vertical, select(up, _mm_set1_ps(1e9f), _mm_set1_ps(-1e9f)),
                                _mm_mul_ps(d[2], reciprocal_sqrt(horizontal2)));
    const __m128i seen_i = _mm_castps_si128(seen);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(bins + i),
                     select(seen_i, bin, _mm_set1_epi32(head.empty_bin)));
    _mm_storeu_ps(slopes + i, select(seen, slope, _mm_set1_ps(-1.0f)));
    _mm_storeu_ps(dxs + i, d[0]);
    _mm_storeu_ps(dys + i, d[1]);
    _mm_storeu_ps(dzs + i, d[2]);
    _mm_storeu_ps(inv_dzs + i, reciprocal(d[2]));
  }
}

void find_floor(const EyeFrame& eye, int empty_bin, const RowRays& rays, RowShades& out) {
  const __m128 zero = _mm_setzero_ps(), two = _mm_set1_ps(2.0f);
  const __m128 px = _mm_set1_ps(eye.x), py = _mm_set1_ps(eye.y);
  const __m128 below_floor = _mm_set1_ps(-eye.z), to_ceiling = _mm_set1_ps(eye.ceiling - eye.z);
  const std::int32_t* const bins = rays.bin.data();
  const float *const dxs = rays.dx.data(), *const dys = rays.dy.data(), *const dzs = rays.dz.data();
  const float* const inv_dzs = rays.inv_dz.data();
  float *const us = out.u.data(), *const vs = out.v.data();
  std::uint32_t* const rgbs = out.rgb.data();
  std::int32_t* const shades = out.shade.data();
  const int n = static_cast<int>(rays.bin.size());
  for (int i = 0; i < n; i += 4) {
    const __m128 dx = _mm_loadu_ps(dxs + i), dy = _mm_loadu_ps(dys + i);
    const __m128 down = _mm_cmplt_ps(_mm_loadu_ps(dzs + i), zero);
    // The floor (z = 0) going down, else the ceiling (z = H): at t = (plane − z₀)/dz.
    const __m128 t = _mm_mul_ps(select(down, below_floor, to_ceiling), _mm_loadu_ps(inv_dzs + i));
    const __m128 fx = _mm_add_ps(px, _mm_mul_ps(t, dx)), fy = _mm_add_ps(py, _mm_mul_ps(t, dy));
    // 0.5 m floor tiles: dark where ⌊2x⌋ + ⌊2y⌋ is odd.
    const __m128i tile = _mm_add_epi32(simd::floor_epi32(_mm_mul_ps(fx, two)),
                                       simd::floor_epi32(_mm_mul_ps(fy, two)));
    const __m128i dark = _mm_cmpeq_epi32(_mm_and_si128(tile, _mm_set1_epi32(1)),
                                         _mm_set1_epi32(1));
    const __m128i floor_rgb = select(dark, _mm_set1_epi32(kFloorDark), _mm_set1_epi32(kFloorLight));
    const __m128i down_i = _mm_castps_si128(down);
    const __m128i seen_i = _mm_xor_si128(
        _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(bins + i)),
                        _mm_set1_epi32(empty_bin)),
        _mm_set1_epi32(-1));
    const __m128 seen = _mm_castsi128_ps(seen_i);
    const __m128i base = select(down_i, floor_rgb, _mm_set1_epi32(kCeiling));
    const __m128i shade = _mm_andnot_si128(down_i, _mm_set1_epi32(1));  // kFull or kQuarter
    _mm_storeu_ps(us + i, _mm_and_ps(seen, fx));
    _mm_storeu_ps(vs + i, _mm_and_ps(seen, fy));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(rgbs + i), _mm_and_si128(seen_i, base));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(shades + i),
                     select(seen_i, shade, _mm_set1_epi32(static_cast<int>(Shade::kBlack))));
  }
}

void find_obstacles(const EyeFrame& eye, int width, const RowRays& rays, AzimuthSurfaces& surfaces,
                    RowShades& out) {
  const float z0 = eye.z;
  const std::int32_t* const bins = rays.bin.data();
  const float* const slopes = rays.slope.data();
  float *const us = out.u.data(), *const vs = out.v.data();
  std::uint32_t* const rgbs = out.rgb.data();
  std::int32_t* const shades = out.shade.data();
  for (int i = 0; i < width; ++i) {
    const float slope = slopes[i];
    const AzimuthSurfaces::Bin& bin = surfaces.bin(bins[i], slope);
    for (int j = 0; j < bin.count; ++j) {
      const Surface& f = bin.surfaces[static_cast<std::size_t>(j)];
      const float z_in = z0 + f.d_in * slope;
      if (z_in < 0) break;  // the floor comes first
      if (z_in <= f.height) {  // the side facing the camera
        us[i] = f.s;
        vs[i] = z_in;
        rgbs[i] = f.side_rgb;
        shades[i] = static_cast<std::int32_t>(Shade::kFull);
        break;
      }
      if (z0 + f.d_out * slope <= f.height) {
        // Over the side, down onto the top: where the ray comes down to the top's height.
        const auto k = static_cast<std::size_t>(i);
        const float t = (f.height - z0) * rays.inv_dz[k];
        us[i] = eye.x + t * rays.dx[k];
        vs[i] = eye.y + t * rays.dy[k];
        rgbs[i] = f.top_rgb;
        shades[i] = static_cast<std::int32_t>(Shade::kFull);
        break;
      }
    }
  }
}

void shade_row(const RowShades& row, int width, std::uint8_t* out) {
  const __m128i zero = _mm_setzero_si128();
  const float *const us = row.u.data(), *const vs = row.v.data();
  const auto* const rgbs = reinterpret_cast<const __m128i*>(row.rgb.data());
  const auto* const shades = reinterpret_cast<const __m128i*>(row.shade.data());
  for (int i = 0; i < width; i += 8) {
    const auto k = static_cast<std::size_t>(i);
    const int count = std::min(8, width - i);
    const __m128 u0 = _mm_loadu_ps(us + i), u1 = _mm_loadu_ps(us + i + 4);
    const __m128 v0 = _mm_loadu_ps(vs + i), v1 = _mm_loadu_ps(vs + i + 4);
    if (!simd::in_detail8_range(u0, u1, v0, v1)) {
      shade_scalar(row, i, count, out);
      continue;
    }
    __m128i d = simd::detail8(u0, u1, v0, v1);
    // The ceiling's texture is a quarter as strong, rounded toward zero as C++ divides.
    const __m128i shade =
        _mm_packs_epi32(_mm_loadu_si128(shades + i / 4), _mm_loadu_si128(shades + i / 4 + 1));
    const __m128i quarter =
        _mm_srai_epi16(_mm_add_epi16(d, _mm_and_si128(_mm_srai_epi16(d, 15), _mm_set1_epi16(3))), 2);
    d = select(_mm_cmpeq_epi16(shade, _mm_set1_epi16(1)), quarter, d);
    d = _mm_andnot_si128(_mm_cmpeq_epi16(shade, _mm_set1_epi16(2)), d);
    // base + d, clamped to 0..255 per channel: saturating byte arithmetic, adding the positive
    // part and subtracting the negative part.
    const __m128i plus = _mm_max_epi16(d, zero), minus = _mm_max_epi16(_mm_sub_epi16(zero, d), zero);
    std::uint8_t tail[24];
    std::uint8_t* dst = count == 8 ? out + 3 * k : tail;
    for (int half = 0; half < 2; ++half) {
      const __m128i p = half == 0 ? plus : _mm_srli_si128(plus, 8);
      const __m128i m = half == 0 ? minus : _mm_srli_si128(minus, 8);
      const __m128i base = _mm_loadu_si128(rgbs + i / 4 + half);
      store_rgb4(_mm_subs_epu8(_mm_adds_epu8(base, in_every_byte(p)), in_every_byte(m)),
                 dst + 12 * half);
    }
    if (count < 8) std::memcpy(out + 3 * k, tail, static_cast<std::size_t>(3 * count));
  }
}

}  // namespace mavi::sim::render
