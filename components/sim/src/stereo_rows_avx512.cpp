// The row passes' AVX-512 instantiation (row_kernels.hpp): this file alone is compiled for AVX-512
// (F, BW, DQ), by a target pragma around the kernels (the rest of the build, and every header
// included before it, stays SSE2), and RowPasses::avx512() hands them out only where the CPU
// has it.
#include <immintrin.h>

#include <cstdint>

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*(), which its (maybe-)uninitialized
// warnings take for an uninitialised read (GCC bug 105593); they are reported as the kernels are
// compiled, at the end of this file, hence for all of it.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "render_texture.hpp"
#include "stereo_rows.hpp"

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512bw,avx512dq"))), \
                             apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,avx512dq")
#endif

#include "lanes_avx512.hpp"
#include "row_kernels.hpp"

namespace mavi::sim::render {
template struct RowKernels<Avx512>;
}  // namespace mavi::sim::render

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace mavi::sim::render {

const RowPasses* RowPasses::avx512() {
  static const bool available = __builtin_cpu_supports("avx512f") &&
                                __builtin_cpu_supports("avx512bw") &&
                                __builtin_cpu_supports("avx512dq");
  static const RowPasses passes{&RowKernels<Avx512>::trace_rays, &RowKernels<Avx512>::find_floor,
                                &RowKernels<Avx512>::shade_row};
  return available ? &passes : nullptr;
}

}  // namespace mavi::sim::render
