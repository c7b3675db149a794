// The row passes' AVX2 instantiation (row_kernels.hpp): this file alone is compiled for AVX2, by a
// target pragma around the kernels (the rest of the build, and every header included before it,
// stays SSE2), and RowPasses::avx2() hands them out only where the CPU has AVX2.
#include <immintrin.h>

#include <cstdint>

#include "render_texture.hpp"
#include "stereo_rows.hpp"

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

#include "lanes_avx2.hpp"
#include "row_kernels.hpp"

namespace mavi::sim::render {
template struct RowKernels<Avx2>;
}  // namespace mavi::sim::render

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace mavi::sim::render {

const RowPasses* RowPasses::avx2() {
  static const bool available = __builtin_cpu_supports("avx2");
  static const RowPasses passes{&RowKernels<Avx2>::trace_rays, &RowKernels<Avx2>::find_floor,
                                &RowKernels<Avx2>::shade_row};
  return available ? &passes : nullptr;
}

}  // namespace mavi::sim::render
