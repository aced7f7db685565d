#include "sph/pair_sums.hpp"

#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>

// The AVX2 and AVX-512 inclusions need GCC's `#pragma GCC target` regions; other compilers (clang,
// for the fuzz build) get the portable loops only, which give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define SCRIBESPH_X86_64 1
#define SCRIBESPH_PAIR_X86 1
// GCC 12's own AVX-512 intrinsics (_mm512_sqrt_pd: an undefined pass-through operand) warn.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#else
#define SCRIBESPH_X86_64 0
#define SCRIBESPH_PAIR_X86 0
#endif
// The 8-wide vector types are internal to this file and every function taking one is inlined, so
// the note that passing them by value changes the ABI between instruction sets does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace scribesph::sph {
namespace {

// Any x86-64 (and any other architecture): GCC lowers the 8-wide operations to what the target has.
namespace portable {
#define SCRIBESPH_PAIR_WIDTH 2
#include "sph/pair_sums_body.inl"
#undef SCRIBESPH_PAIR_WIDTH
}  // namespace portable

#if SCRIBESPH_X86_64
// No "fma" in either target list: with -ffp-contract=off none would be fused anyway, and leaving it
// out keeps the instruction selection free of it by construction.
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
#define SCRIBESPH_PAIR_WIDTH 4
#include "sph/pair_sums_body.inl"
#undef SCRIBESPH_PAIR_WIDTH
}  // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq")
namespace avx512 {
#define SCRIBESPH_PAIR_WIDTH 8
#include "sph/pair_sums_body.inl"
#undef SCRIBESPH_PAIR_WIDTH
}  // namespace avx512
#pragma GCC pop_options
#endif

}  // namespace

bool simd_isa_supported(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::sse2:
      return true;
    case SimdIsa::avx2:
#if SCRIBESPH_X86_64
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
    case SimdIsa::avx512:
#if SCRIBESPH_X86_64
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq");
#else
      return false;
#endif
  }
  return false;
}

SimdIsa best_simd_isa() {
  SimdIsa best = SimdIsa::sse2;
  if (simd_isa_supported(SimdIsa::avx2)) best = SimdIsa::avx2;
  if (simd_isa_supported(SimdIsa::avx512)) best = SimdIsa::avx512;
  // A narrower set on request (measurements, tests); never a wider one than the CPU has.
  if (const char* asked = std::getenv("SCRIBESPH_SIMD")) {
    if (!std::strcmp(asked, "sse2")) best = SimdIsa::sse2;
    else if (!std::strcmp(asked, "avx2") && best == SimdIsa::avx512) best = SimdIsa::avx2;
  }
  return best;
}

const char* simd_isa_name(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::sse2: return "sse2";
    case SimdIsa::avx2: return "avx2";
    case SimdIsa::avx512: return "avx512";
  }
  return "?";
}

PairKernels pair_kernels(SimdIsa isa) {
#if SCRIBESPH_X86_64
  if (isa == SimdIsa::avx512 && simd_isa_supported(isa)) return {isa, &avx512::gradient_sums, &avx512::force_sums};
  if (isa == SimdIsa::avx2 && simd_isa_supported(isa)) return {isa, &avx2::gradient_sums, &avx2::force_sums};
#else
  (void)isa;
#endif
  return {SimdIsa::sse2, &portable::gradient_sums, &portable::force_sums};
}

}  // namespace scribesph::sph
