#pragma once
// The corrected SPH velocity gradient at one particle (Randles & Libersky 1996):
//   L_i = G_i M_i⁻¹,  G_i = Σ_j V_j (v_j − v_i) ⊗ ∇_i W_ij,  M_i = Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij.
// For a linear field v = A x + b, G_i = A M_i, so L_i = A exactly at every particle with a regular M_i,
// surface particles included. With ∇_i W_ij = F(r) r, r = x_i − x_j, M_i = −Σ V_j F r ⊗ r is symmetric.
// A particle whose neighbours do not span 3D (det M tiny) keeps the uncorrected G_i.
//
// The solver forms the sums with the SIMD loops of sph/pair_sums.hpp and finishes them here
// (velocity_gradient_from_sums); velocity_gradient() below is the same formula as one plain loop,
// the readable reference that tests compare the fast path with.
#include <cmath>
#include <cstdint>
#include <span>

#include "core/tensor.hpp"
#include "sph/kernel.hpp"
#include "sph/pair_sums.hpp"
#include "sph/particles.hpp"

namespace scribesph::sph {

// L_i from the sums of sph/pair_sums.hpp (which leave out F(0), applied here); `correction`, when
// given, receives M_i⁻¹ (or I where the uncorrected gradient is kept).
inline Mat3 velocity_gradient_from_sums(const GradientSums& s, double f0, Mat3* correction = nullptr) {
  const double m00 = f0 * s.m[0], m11 = f0 * s.m[1], m22 = f0 * s.m[2];
  const double m01 = f0 * s.m[3], m12 = f0 * s.m[4], m02 = f0 * s.m[5];
  const Mat3 m{{{{m00, m01, m02}, {m01, m11, m12}, {m02, m12, m22}}}};
  Mat3 g;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) g(a, b) = f0 * s.g[3 * a + b];
  const double det = determinant(m);
  const Mat3 c = det > 1e-6 ? inverse(m, det) : Mat3::identity();
  if (correction) *correction = c;
  return g * c;
}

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
