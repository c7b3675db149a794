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
void shade_scalar(const RowBuffers& row, int first, int count, std::uint8_t* out) {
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

RowBuffers::RowBuffers(int width)
    : padded_width((width + 7) / 8 * 8),
      bin(static_cast<std::size_t>(padded_width)),
      slope(bin.size()),
      dx(bin.size()),
      dy(bin.size()),
      dz(bin.size()),
      u(bin.size()),
      v(bin.size()),
      rgb(bin.size()),
      shade(bin.size()) {}

void trace_row(const ViewFrame& view, int row, const float* w, RowBuffers& out) {
  // The ray of pixel u: w·R₀ + (cx/f·R₁ − y·R₂) + u·(−R₁/f), the part in brackets the row's.
  const float y = (static_cast<float>(row) - view.cy) / view.focal;
  __m128 start[3], step[3], axis[3];
  for (int k = 0; k < 3; ++k) {
    start[k] = _mm_set1_ps(view.cx / view.focal * view.r1[k] - y * view.r2[k]);
    step[k] = _mm_set1_ps(-view.r1[k] / view.focal);
    axis[k] = _mm_set1_ps(view.r0[k]);
  }
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f), two = _mm_set1_ps(2.0f);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF));
  const __m128 bins_per_unit = _mm_set1_ps(view.bins / 4.0f);
  const __m128 last_bin = _mm_set1_ps(static_cast<float>(view.bins - 1));
  const __m128 px = _mm_set1_ps(view.x), py = _mm_set1_ps(view.y);
  const __m128 below_floor = _mm_set1_ps(-view.z), to_ceiling = _mm_set1_ps(view.ceiling - view.z);
  for (int i = 0; i < out.padded_width; i += 4) {
    const auto k = static_cast<std::size_t>(i);
    const __m128 u = _mm_add_ps(_mm_set1_ps(static_cast<float>(i)), _mm_set_ps(3, 2, 1, 0));
    const __m128 wv = w ? _mm_loadu_ps(w + i) : one;
    const __m128 seen = _mm_cmpord_ps(wv, wv);  // w is NaN outside a fisheye's image circle
    __m128 d[3];
    for (int c = 0; c < 3; ++c) {
      d[c] = _mm_add_ps(_mm_mul_ps(wv, axis[c]), _mm_add_ps(start[c], _mm_mul_ps(u, step[c])));
    }
    // The diamond angle (diamond_angle.hpp) without branches: the quadrant's offset plus |dy| or
    // |dx| over |dx| + |dy|, |dx| in the odd quadrants (1 and 3).
    const __m128 ax = _mm_and_ps(d[0], abs_mask), ay = _mm_and_ps(d[1], abs_mask);
    const __m128 neg_x = _mm_cmplt_ps(d[0], zero), neg_y = _mm_cmplt_ps(d[1], zero);
    const __m128 odd = _mm_xor_ps(neg_x, neg_y);
    const __m128 quadrant = _mm_add_ps(_mm_and_ps(neg_y, two), _mm_and_ps(odd, one));
    const __m128 sum = _mm_max_ps(_mm_add_ps(ax, ay), _mm_set1_ps(1e-30f));
    const __m128 diamond = _mm_add_ps(quadrant, _mm_div_ps(select(odd, ax, ay), sum));
    const __m128i bin = _mm_cvttps_epi32(_mm_min_ps(_mm_mul_ps(diamond, bins_per_unit), last_bin));
    // Slope: height per metre of horizontal travel; a vertical ray, ±1e9.
    const __m128 horizontal = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(ax, ax), _mm_mul_ps(ay, ay)));
    const __m128 vertical = _mm_cmple_ps(horizontal, _mm_set1_ps(1e-9f));
    const __m128 down = _mm_cmplt_ps(d[2], zero);
    const __m128 slope = select(vertical, select(down, _mm_set1_ps(-1e9f), _mm_set1_ps(1e9f)),
                                _mm_div_ps(d[2], _mm_max_ps(horizontal, _mm_set1_ps(1e-9f))));
    // The floor (z = 0) going down, else the ceiling (z = H): at t = (plane − z₀)/dz.
    const __m128 t = _mm_div_ps(select(down, below_floor, to_ceiling), d[2]);
    const __m128 fx = _mm_add_ps(px, _mm_mul_ps(t, d[0]));
    const __m128 fy = _mm_add_ps(py, _mm_mul_ps(t, d[1]));
    // 0.5 m floor tiles: dark where ⌊2x⌋ + ⌊2y⌋ is odd.
    const __m128i tile = _mm_add_epi32(simd::floor_epi32(_mm_mul_ps(fx, two)),
                                       simd::floor_epi32(_mm_mul_ps(fy, two)));
    const __m128i dark = _mm_cmpeq_epi32(_mm_and_si128(tile, _mm_set1_epi32(1)),
                                         _mm_set1_epi32(1));
    const __m128i floor_rgb = select(dark, _mm_set1_epi32(kFloorDark), _mm_set1_epi32(kFloorLight));
    const __m128i down_i = _mm_castps_si128(down), seen_i = _mm_castps_si128(seen);
    const __m128i base = select(down_i, floor_rgb, _mm_set1_epi32(kCeiling));
    const __m128i shade = _mm_andnot_si128(down_i, _mm_set1_epi32(1));  // kFull or kQuarter
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&out.bin[k]),
                     select(seen_i, bin, _mm_set1_epi32(view.empty_bin)));
    _mm_storeu_ps(&out.slope[k], select(seen, slope, _mm_set1_ps(-1.0f)));
    _mm_storeu_ps(&out.dx[k], d[0]);
    _mm_storeu_ps(&out.dy[k], d[1]);
    _mm_storeu_ps(&out.dz[k], d[2]);
    _mm_storeu_ps(&out.u[k], _mm_and_ps(seen, fx));
    _mm_storeu_ps(&out.v[k], _mm_and_ps(seen, fy));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&out.rgb[k]), _mm_and_si128(seen_i, base));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&out.shade[k]),
                     select(seen_i, shade, _mm_set1_epi32(static_cast<int>(Shade::kBlack))));
  }
}

void find_obstacles(const ViewFrame& view, int width, AzimuthSurfaces& surfaces, RowBuffers& row) {
  const float z0 = view.z;
  for (int i = 0; i < width; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const float slope = row.slope[k];
    const AzimuthSurfaces::Span span = surfaces.surfaces(row.bin[k], slope);
    for (int j = 0; j < span.count; ++j) {
      const Surface& f = span.first[j];
      const float z_in = z0 + f.d_in * slope;
      if (z_in < 0) break;  // the floor comes first
      if (z_in <= f.height) {  // the side facing the camera
        row.u[k] = f.s;
        row.v[k] = z_in;
        row.rgb[k] = f.side_rgb;
        row.shade[k] = static_cast<std::int32_t>(Shade::kFull);
        break;
      }
      if (z0 + f.d_out * slope <= f.height) {
        // Over the side, down onto the top: where the ray comes down to the top's height.
        const float t = (f.height - z0) / row.dz[k];
        row.u[k] = view.x + t * row.dx[k];
        row.v[k] = view.y + t * row.dy[k];
        row.rgb[k] = f.top_rgb;
        row.shade[k] = static_cast<std::int32_t>(Shade::kFull);
        break;
      }
    }
  }
}

void shade_row(const RowBuffers& row, int width, std::uint8_t* out) {
  const __m128i zero = _mm_setzero_si128();
  for (int i = 0; i < width; i += 8) {
    const auto k = static_cast<std::size_t>(i);
    const int count = std::min(8, width - i);
    const __m128 u0 = _mm_loadu_ps(&row.u[k]), u1 = _mm_loadu_ps(&row.u[k + 4]);
    const __m128 v0 = _mm_loadu_ps(&row.v[k]), v1 = _mm_loadu_ps(&row.v[k + 4]);
    if (!simd::in_detail8_range(u0, u1, v0, v1)) {
      shade_scalar(row, i, count, out);
      continue;
    }
    __m128i d = simd::detail8(u0, u1, v0, v1);
    // The ceiling's texture is a quarter as strong, rounded toward zero as C++ divides.
    const __m128i shade =
        _mm_packs_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(&row.shade[k])),
                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(&row.shade[k + 4])));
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
      const __m128i base = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&row.rgb[k + 4 * half]));
      store_rgb4(_mm_subs_epu8(_mm_adds_epu8(base, in_every_byte(p)), in_every_byte(m)),
                 dst + 12 * half);
    }
    if (count < 8) std::memcpy(out + 3 * k, tail, static_cast<std::size_t>(3 * count));
  }
}

}  // namespace mavi::sim::render
