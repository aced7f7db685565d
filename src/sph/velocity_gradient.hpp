#pragma once
// The corrected SPH velocity gradient at one particle (Randles & Libersky 1996):
//   L_i = G_i M_i⁻¹,  G_i = Σ_j V_j (v_j − v_i) ⊗ ∇_i W_ij,  M_i = Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij.
// For a linear field v = A x + b, G_i = A M_i, so L_i = A exactly at every particle with a regular M_i,
// surface particles included. With ∇_i W_ij = F(r) r, r = x_i − x_j, M_i = −Σ V_j F r ⊗ r is symmetric.
// M_i is symmetric positive semi-definite, ≈ I inside the body. Where the neighbours do not span 3D
// (a few failed particles flung off as a fragment, a thin sliver), M_i has eigenvalues near zero
// and M_i⁻¹ would multiply every stress and velocity difference by up to 1/λ_min (10³ measured in the
// fragment of docs/robustness.md, which then exploded). The correction used is therefore M_i⁻¹ with
// M_i's eigenvalues floored at correction_eigenvalue_floor: C_i = Σ_k q_k q_kᵀ / max(λ_k, λ_c). It is
// M_i⁻¹ exactly wherever λ_min ≥ λ_c, which on the initial lattice is everywhere (faces ≥ 0.49,
// edges ≥ 0.27, corners ≥ 0.21 for both kernels at h = 1.2–1.3 Δp), bounds the amplification at
// 1/λ_c elsewhere, and is continuous in M_i (no switch). The stress term of the momentum equation
// uses the same C_i, so the energy conjugacy of the scheme (sph/solver.hpp) holds for any C_i.
//
// The solver forms the sums with the SIMD loops of sph/pair_sums.hpp and finishes them with
// velocity_gradient_from_sums (sph/gradient_correction.hpp, shared with the CUDA backend); velocity_gradient() below is the same formula as one plain loop,
// the readable reference that tests compare the fast path with.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "core/symmetric_eigen.hpp"
#include "sph/gradient_correction.hpp"
#include "core/tensor.hpp"
#include "sph/kernel.hpp"
#include "sph/pair_sums.hpp"
#include "sph/particles.hpp"

namespace scribesph::sph {

// Reference: one neighbour after the other in list order, ∇W with the same float-rounded φ as the
// solver; eroded neighbours and those outside the support do not count.
inline Mat3 velocity_gradient(const Particles& p, std::span<const std::uint32_t> neighbours,
                              std::span<const double> volume, const Kernel& kernel, std::size_t i,
                              Mat3* correction = nullptr) {
  const double support2 = kernel.support_radius() * kernel.support_radius();
  GradientSums s;
  for (const std::uint32_t j : neighbours) {
    const Vec3 r = p.position[i] - p.position[j];
    const double r2 = norm2(r);
    if (!(r2 < support2) || p.is_eroded(j)) continue;
    const double phi = static_cast<float>(kernel.gradient_shape(std::sqrt(r2)));
    const Vec3 fr = r * (-volume[j] * phi);
    const Vec3 w = p.velocity[i] - p.velocity[j];
    s.m[0] += fr.x * r.x; s.m[1] += fr.y * r.y; s.m[2] += fr.z * r.z;
    s.m[3] += fr.x * r.y; s.m[4] += fr.y * r.z; s.m[5] += fr.x * r.z;
    for (int a = 0; a < 3; ++a) {
      s.g[3 * a] += w[a] * fr.x;
      s.g[3 * a + 1] += w[a] * fr.y;
      s.g[3 * a + 2] += w[a] * fr.z;
    }
  }
  return velocity_gradient_from_sums(s, kernel.gradient_factor(0.0), correction);
}

}  // namespace scribesph::sph
