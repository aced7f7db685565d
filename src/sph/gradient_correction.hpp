#pragma once
// The bounded kernel-gradient correction C_i and the velocity gradient L_i = G_i C_i from the pair
// sums (sph/velocity_gradient.hpp explains both), for the CPU solver and the CUDA backend alike.
#include <algorithm>

#include "core/hd.hpp"
#include "core/symmetric_eigen.hpp"
#include "core/tensor.hpp"
#include "sph/pair_sums.hpp"

namespace scribesph::sph {

// λ_c: half the smallest eigenvalue of M on a block's corner (0.21), so that every particle of an
// undeformed block, corners included, is corrected exactly; the amplification is at most 10.
inline constexpr double correction_eigenvalue_floor = 0.1;

// C = M⁻¹ with the eigenvalues of the symmetric M floored at correction_eigenvalue_floor.
SCRIBESPH_HD inline Mat3 bounded_correction(const Mat3& m) {
  constexpr double floor = correction_eigenvalue_floor;
  // M − λ_c I positive definite (Sylvester's criterion on its leading minors): the plain inverse.
  const double a = m(0, 0) - floor, b = m(1, 1) - floor, c = m(2, 2) - floor;
  const double d = m(0, 1), e = m(1, 2), f = m(0, 2);
  if (a > 0.0 && a * b - d * d > 0.0 && a * (b * c - e * e) - d * (d * c - e * f) + f * (d * e - b * f) > 0.0) {
    return inverse(m, determinant(m));
  }
  const SymmetricEigen eig = symmetric_eigen({m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(1, 2), m(0, 2)});
  Mat3 out{};
  for (int k = 0; k < 3; ++k) {
    const double g = 1.0 / std::max(eig.values[k], floor);
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) out(r, q) += eig.vectors(r, k) * eig.vectors(q, k) * g;
  }
  return out;
}

// L_i from the sums of sph/pair_sums.hpp (which leave out F(0), applied here); `correction`, when
// given, receives C_i (bounded_correction of M_i).
SCRIBESPH_HD inline Mat3 velocity_gradient_from_sums(const GradientSums& s, double f0, Mat3* correction = nullptr) {
  const double m00 = f0 * s.m[0], m11 = f0 * s.m[1], m22 = f0 * s.m[2];
  const double m01 = f0 * s.m[3], m12 = f0 * s.m[4], m02 = f0 * s.m[5];
  const Mat3 m{{{{m00, m01, m02}, {m01, m11, m12}, {m02, m12, m22}}}};
  Mat3 g;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) g(a, b) = f0 * s.g[3 * a + b];
  const Mat3 c = bounded_correction(m);
  if (correction) *correction = c;
  return g * c;
}

}  // namespace scribesph::sph
