#pragma once
// The two sums over a particle's neighbours that take nine tenths of a step (docs/performance.md):
//   gradient sums  M_i = Σ_j V_j F_ij r_ij ⊗ r_ij,  G_i = Σ_j V_j F_ij (v_j − v_i) ⊗ r_ij   (stage 3)
//   force sums     Σ_j V_j ∇W_ij,  Σ_j σ_j M_j⁻¹ V_j ∇W_ij,  Σ_j m_j T_ij ∇W_ij,
//                  Σ_j −½ m_j v_ij · T_ij ∇W_ij                                             (stage 4)
// with ∇_i W_ij = F_ij r_ij, r_ij = x_i − x_j, F_ij = F(0) φ_ij (sph/kernel.hpp: gradient_shape),
// T_ij the artificial viscosity and stress (sph/solver.hpp has the equations). The sums are returned
// without the factor F(0), which the caller applies once.
//
// Why this file exists: these loops are SIMD over neighbours, eight list entries at a time. Lane k
// sums the entries e ≡ k (mod 8) of the particle's (index-sorted) list, and the eight lanes are added
// at the end in one fixed order, ((0+1)+(2+3))+((4+5)+(6+7)). The same body is compiled three times
// (pair_sums.cpp): for any x86-64 (SSE2: each 8-wide operation is four 2-wide ones), for AVX2, and
// for AVX-512 (hardware gathers), and the fastest the CPU supports is chosen at run time. No
// instruction set changes a result: every lane does the same IEEE operations in the same order in
// all three (the build has -ffp-contract=off, so no FMA is fused in), so the sums do not depend on
// the instruction set, nor on the number of threads; tests/sph/test_pair_sums.cpp checks it.
#include <cstddef>
#include <cstdint>

#include "sph/settings.hpp"

namespace scribesph::sph {

// Per-particle bits that the pair loops read from the neighbours.
enum PairFlag : std::int64_t {
  pair_eroded = 1 << 0,   // out of the interactions
  pair_tensile = 1 << 1,  // carries an artificial stress R_j (some principal stress tensile)
};

// What both loops read of every neighbour, in one 64-byte record (one cache line, loaded whole and
// transposed across eight neighbours where the instruction set allows). The solver fills it before
// stage 3 and updates `volume` (to m/ρ after the density update) and `flags` before stage 4.
struct alignas(64) PairRecord {
  double x = 0.0, y = 0.0, z = 0.0;
  double volume = 0.0;  // m_j / ρ_j
  double vx = 0.0, vy = 0.0, vz = 0.0;
  std::int64_t flags = 0;  // PairFlag bits
};
static_assert(sizeof(PairRecord) == 64);

// What stage 4 reads of every neighbour besides its PairRecord: the corrected stress σ_j M_j⁻¹
// (row-major; its first eight components in one cache line, the ninth with the scalars) and the
// scalars of the viscosity and of the dissipative sums. Filled by stage 3.
struct alignas(64) PairStress {
  double a[8] = {};  // (σ M⁻¹)_00, _01, _02, _10, _11, _12, _20, _21
};
struct alignas(32) PairScalars {
  double a22 = 0.0;  // (σ M⁻¹)_22
  double mass = 0.0, density = 0.0, sound_speed = 0.0;
};
static_assert(sizeof(PairStress) == 64 && sizeof(PairScalars) == 32);

// Everything the loops read, as arrays indexed by particle (the artificial stresses R_j as xx, yy,
// zz, xy, yz, xz).
struct PairData {
  const PairRecord* record = nullptr;
  const PairStress* stress = nullptr;
  const PairScalars* scalars = nullptr;
  const double* artificial_stress = nullptr;  // 6 per particle
  // Kernel and pair-term constants.
  bool wendland = true;        // else cubic spline
  double inv_h = 0.0;          // 1/h
  double support2 = 0.0;       // (2h)²
  double kernel_norm = 0.0;    // W's normalisation, 21/(16π h³) or 1/(π h³)
  double inv_w_spacing = 0.0;  // 1/W(Δp), for the artificial-stress factor f = (W/W(Δp))⁴
  double h = 0.0;              // the finest level's on a graded block
  double eta2 = 0.0;           // 0.01 h², the viscosity's regulariser
  // A graded block's smoothing lengths (one per particle, docs/grading.md), or nullptr for one h:
  // then every pair takes h_ij = (h_i + h_j)/2 (sph/pair_terms.hpp: pair_smoothing) instead of the
  // constants above, at the cost of a gather and two divisions per pair.
  const double* smoothing_length = nullptr;
  double alpha = 0.0, beta = 0.0;
  bool artificial_stress_on = false;
};

// One particle's list: its neighbours' indices and, per entry, the cached φ_ij.
struct PairList {
  std::size_t i = 0;
  const std::uint32_t* neighbours = nullptr;
  std::size_t count = 0;
  float* shapes = nullptr;  // gradient sums: written (in-support entries); force sums: read
};

struct GradientSums {
  double m[6] = {};  // M: xx, yy, zz, xy, yz, xz
  double g[9] = {};  // G row-major: g[3a + b] = Σ V F (v_j − v_i)_a r_b
};

struct ForceSums {
  double volume_gradient[3] = {};  // Σ V_j φ r
  double stress_gradient[3] = {};  // Σ σ_j M_j⁻¹ V_j φ r
  double dissipative[3] = {};      // Σ m_j T_ij φ r
};


struct PairKernels {
  SimdIsa isa = SimdIsa::sse2;
  void (*gradient)(const PairData&, const PairList&, GradientSums&) = nullptr;
  void (*force)(const PairData&, const PairList&, ForceSums&) = nullptr;
};

// The widest instruction set this CPU supports, unless the environment variable SCRIBESPH_SIMD
// (sse2, avx2, avx512) asks for a narrower one (for tests and measurements).
SimdIsa best_simd_isa();
bool simd_isa_supported(SimdIsa isa);
PairKernels pair_kernels(SimdIsa isa);
const char* simd_isa_name(SimdIsa isa);

}  // namespace scribesph::sph
