#pragma once
// One image row of a stereo pair, in passes over small row buffers (a few kB each, in L1):
//
//  1. trace_rays (vector, row_kernels.hpp), once for both views, which look along the same rays:
//     each pixel's ray in the world, its azimuth bin and its slope.
//  2. per view, find_floor (vector): where the ray meets the floor (going down) or the ceiling,
//     that pixel's texture coordinates and colour unless an obstacle is in the way;
//  3. per view, find_obstacles (scalar, per pixel): the bin's obstacles (azimuth_surfaces.hpp),
//     nearest first, against the pixel's height along the ray: below an obstacle's top where the
//     ray enters it, the side; above it there, and below it where the ray leaves, the top; else
//     the next one. What is hit replaces the floor's or ceiling's coordinates and colour;
//  4. per view, shade_row (vector): the texture at those coordinates (render_texture.hpp) around
//     each pixel's base colour, into rgb8.
//
// The vector passes come in SSE2 (the build's baseline), AVX2 and AVX-512, chosen by what the
// CPU has (RowPasses::best); SSE2 and AVX2 give the same bits, AVX-512 but for its finer
// reciprocal estimates (lanes_avx512.hpp).
//
// A pixel (u, v) of either lens looks along (x, y, w) in the optical frame, x = (u − cx)/f,
// y = (v − cy)/f: w = 1 for a pinhole; for an equidistant fisheye (r = f·θ, r = |(x, y)| = θ) the
// unit ray (sin θ cos φ, sin θ sin φ, cos θ) is θ/sin θ times shorter than (x, y, θ/tan θ), and
// only the direction matters here (the azimuth, the slope and where it meets a plane are all
// unchanged by scale). In the head frame that ray is (w, −x, −y); in the world
// w·R₀ − x·R₁ − y·R₂ with R's columns Rₖ, linear along a row but for w.
#include <cstdint>
#include <vector>

#include "azimuth_surfaces.hpp"

namespace mavi::sim::render {

// The head's rays in the world for one frame, in float.
struct HeadFrame {
  float r0[3]{}, r1[3]{}, r2[3]{};  // the head's axes in the world (R's columns)
  float focal = 0, cx = 0, cy = 0;  // px
  int bins = 0;                     // azimuth bins, uniform in diamond angle over [0, 4)
  int empty_bin = 0;                // for pixels that see nothing (outside a fisheye's circle)
};

// A view's camera centre (m) and the ceiling's height.
struct EyeFrame {
  float x = 0, y = 0, z = 0, ceiling = 0;
};

// Row buffers are rounded up to a multiple of 32 pixels (the widest vector step).
int padded(int width);

struct RowRays {
  explicit RowRays(int width);
  std::vector<std::int32_t> bin;
  std::vector<float> slope;       // height gained per metre along the ray's horizontal
  std::vector<float> dx, dy, dz;  // the ray in the world, not normalised
  std::vector<float> inv_dz;      // 1/dz
};

// What is drawn at a pixel before texture: a base colour and how the texture applies.
enum class Shade : std::int32_t { kFull = 0, kQuarter = 1, kBlack = 2 };  // ceiling: a quarter

struct RowShades {
  explicit RowShades(int width);
  std::vector<float> u, v;         // texture coordinates, m
  std::vector<std::uint32_t> rgb;  // base colour, r | g << 8 | b << 16
  std::vector<std::int32_t> shade;
};

// Colours, r | g << 8 | b << 16. The floor: 0.5 m tiles, light and dark; the ceiling: off-white.
inline constexpr std::uint32_t kFloorLight = 160 | 130 << 8 | 95 << 16;
inline constexpr std::uint32_t kFloorDark = 120 | 95 << 8 | 70 << 16;
inline constexpr std::uint32_t kCeiling = 235 | 235 << 8 | 230 << 16;

// The vector passes of one instruction set.
struct RowPasses {
  // Pass 1 for row `row`, all padded(width) pixels; `w`: the row's w (NaN outside the image
  // circle), or null for a pinhole.
  void (*trace_rays)(const HeadFrame& head, int row, const float* w, RowRays& rays);
  // Pass 2, all padded(width) pixels; pixels of the empty bin are black.
  void (*find_floor)(const EyeFrame& eye, int empty_bin, const RowRays& rays, RowShades& out);
  // Pass 4: `width` pixels of rgb8 into `out`.
  void (*shade_row)(const RowShades& row, int width, std::uint8_t* out);

  static const RowPasses& sse2();
  static const RowPasses* avx2();    // null where the CPU has no AVX2
  static const RowPasses* avx512();  // null where the CPU has no AVX-512 F, BW and DQ
  static const RowPasses& best();
};

// Pass 3 over `width` pixels.
void find_obstacles(const EyeFrame& eye, int width, const RowRays& rays, AzimuthSurfaces& surfaces,
                    RowShades& out);
// Pass 4 the scalar way, for `count` pixels from `first`: where texture coordinates are beyond
// the vector passes' range.
void shade_scalar(const RowShades& row, int first, int count, std::uint8_t* out);

}  // namespace mavi::sim::render
