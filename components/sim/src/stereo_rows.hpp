#pragma once
// One image row of a view, in three passes over small row buffers (a few kB, in L1):
//
//  1. trace_row (SSE2, four pixels at a time): each pixel's ray in the world, its azimuth bin, its
//     slope, and where it meets the floor (ray going down) or the ceiling — that pixel's colour
//     unless an obstacle is in the way.
//  2. find_obstacles (scalar, per pixel): the bin's obstacles (azimuth_surfaces.hpp), nearest
//     first, against the pixel's height along the ray: below an obstacle's top where the ray
//     enters it, the side; above it there, and below it where the ray leaves, the top; else the
//     next one. What is hit replaces the floor's or ceiling's texture coordinates and colour.
//  3. shade_row (SSE2, eight pixels at a time): the texture at those coordinates
//     (render_texture.hpp) around each pixel's base colour, into rgb8.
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

// A view's camera in the world for one frame, in float.
struct ViewFrame {
  float x = 0, y = 0, z = 0;  // the camera centre, m
  float ceiling = 0;          // m
  float r0[3]{}, r1[3]{}, r2[3]{};  // the head's axes in the world (R's columns)
  float focal = 0, cx = 0, cy = 0;  // px
  int bins = 0;                     // azimuth bins, uniform in diamond angle over [0, 4)
  int empty_bin = 0;                // for pixels that see nothing (outside a fisheye's circle)
};

// What is drawn at a pixel before texture: a base colour and how the texture applies.
enum class Shade : std::int32_t { kFull = 0, kQuarter = 1, kBlack = 2 };  // ceiling: a quarter

struct RowBuffers {
  explicit RowBuffers(int width);  // rounded up to a multiple of 8 pixels
  int padded_width;
  std::vector<std::int32_t> bin;
  std::vector<float> slope;       // height gained per metre along the ray's horizontal
  std::vector<float> dx, dy, dz;  // the ray in the world, not normalised
  std::vector<float> u, v;        // texture coordinates, m
  std::vector<std::uint32_t> rgb;  // base colour, r | g << 8 | b << 16
  std::vector<std::int32_t> shade;
};

// Pass 1 for row `row`; `w`: the row's w (NaN outside the image circle), or null for a pinhole.
void trace_row(const ViewFrame& view, int row, const float* w, RowBuffers& out);
// Pass 2 over `width` pixels.
void find_obstacles(const ViewFrame& view, int width, AzimuthSurfaces& surfaces, RowBuffers& row);
// Pass 3: `width` pixels of rgb8 into `out`.
void shade_row(const RowBuffers& row, int width, std::uint8_t* out);

}  // namespace mavi::sim::render
