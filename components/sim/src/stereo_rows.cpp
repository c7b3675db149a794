#include "stereo_rows.hpp"

#include <algorithm>
#include <cstring>

#include "lanes_sse2.hpp"
#include "render_texture.hpp"
#include "row_kernels.hpp"

namespace mavi::sim::render {

int padded(int width) { return (width + 31) / 32 * 32; }

RowRays::RowRays(int width)
    : bin(static_cast<std::size_t>(padded(width))),
      slope(bin.size()),
      dx(bin.size()),
      dy(bin.size()),
      dz(bin.size()),
      inv_dz(bin.size()) {}

RowShades::RowShades(int width)
    : u(static_cast<std::size_t>(padded(width))), v(u.size()), rgb(u.size()), shade(u.size()) {}

void find_obstacles(const EyeFrame& eye, int width, const RowRays& rays, AzimuthSurfaces& surfaces,
                    RowShades& out) {
  const float z0 = eye.z;
  const std::int32_t* const bins = rays.bin.data();
  const float* const slopes = rays.slope.data();
  float *const us = out.u.data(), *const vs = out.v.data();
  std::uint32_t* const rgbs = out.rgb.data();
  std::int32_t* const shades = out.shade.data();
  // Raw pointers and copies, as the compiler would reload them after every store otherwise.
  const AzimuthSurfaces::First* const firsts = surfaces.firsts();
  const std::uint32_t frame = surfaces.frame();
  for (int i = 0; i < width; ++i) {
    const float slope = slopes[i];
    const int bin = bins[i];
    const AzimuthSurfaces::First& first = firsts[bin];
    if (first.frame != frame) surfaces.walk(bin);
    const int count = first.count;
    // The nearest obstacle from the bin's First; the others, rarely, from further().
    for (int j = 0; j < count; ++j) {
      const Surface& f = j == 0 ? first.surface : surfaces.further(bin, j);
      const float z_in = z0 + f.d_in * slope;
      if (z_in < 0) break;     // the floor comes first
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

const RowPasses& RowPasses::sse2() {
  static const RowPasses passes{&RowKernels<Sse2>::trace_rays, &RowKernels<Sse2>::find_floor,
                                &RowKernels<Sse2>::shade_row};
  return passes;
}

const RowPasses& RowPasses::best() {
  static const RowPasses& passes = avx512() ? *avx512() : avx2() ? *avx2() : sse2();
  return passes;
}

}  // namespace mavi::sim::render
