#pragma once
// The per-pair terms of the two neighbour sums (sph/pair_sums.hpp), written once over a lane type T:
// the CPU's SIMD loops (sph/pair_sums_body.inl) instantiate them with their 8-lane vector V, the CUDA
// backend and its host twin (src/gpu/) with double, one lane per thread. Each term is the same IEEE
// operations in the same order for every T, so a lane of the SIMD loop and a thread of the GPU loop
// compute the same bits (with no FMA contraction: -ffp-contract=off, nvcc --fmad=false).
//
// Masks are the caller's business (a T of V is eight pairs, some of them out of the support); the
// terms only need `lane_sqrt` and `select`, which V's own namespace supplies and which are defined
// here for double.
#include <cmath>

#include "core/hd.hpp"
#include "sph/pair_sums.hpp"

namespace scribesph::sph {
#include "sph/pair_terms.inl"
}  // namespace scribesph::sph
