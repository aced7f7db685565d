// The kernel-gradient correction C = M⁻¹ with M's eigenvalues floored (sph/velocity_gradient.hpp):
//  - where every eigenvalue of M is at or above the floor it is the plain inverse, bit for bit;
//  - below, it is Σ q qᵀ / max(λ, λ_c): checked against a matrix built from known eigenpairs;
//  - it is continuous across the floor, and its largest eigenvalue never exceeds 1/λ_c, also for a
//    rank-one M (a particle with a single neighbour) and M = 0 (none);
//  - a particle of a fragment whose neighbours lie almost in a plane gets a correction bounded by
//    1/λ_c, where M⁻¹ would amplify by about 1/ε.
#include <gtest/gtest.h>

#include <cmath>

#include "core/symmetric_eigen.hpp"
#include "sph/velocity_gradient.hpp"

namespace {
using namespace scribesph;
using sph::bounded_correction;
using sph::correction_eigenvalue_floor;

// Q diag(l) Qᵀ for the rotation Q about the axis (1, 2, 3) by 0.7 rad.
Mat3 with_eigenvalues(double l0, double l1, double l2) {
  const Vec3 axis = normalized(Vec3{1, 2, 3});
  const double c = std::cos(0.7), s = std::sin(0.7);
  Mat3 q;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) q(a, b) = (a == b ? c : 0.0) + (1 - c) * axis[a] * axis[b];
  q(0, 1) -= s * axis.z; q(0, 2) += s * axis.y; q(1, 0) += s * axis.z;
  q(1, 2) -= s * axis.x; q(2, 0) -= s * axis.y; q(2, 1) += s * axis.x;
  const double l[3] = {l0, l1, l2};
  Mat3 m{};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m(a, b) += q(a, k) * q(b, k) * l[k];
  return m;
}

double max_abs_difference(const Mat3& x, const Mat3& y) {
  double d = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) d = std::max(d, std::abs(x(a, b) - y(a, b)));
  return d;
}

double largest_eigenvalue(const Mat3& c) {
  const SymmetricEigen e = symmetric_eigen({c(0, 0), c(1, 1), c(2, 2), c(0, 1), c(1, 2), c(0, 2)});
  return std::max({e.values.x, e.values.y, e.values.z});
}

TEST(BoundedCorrection, IsThePlainInverseAboveTheFloor) {
  for (const Mat3& m : {with_eigenvalues(1.0, 0.9, 0.95), with_eigenvalues(0.5, 0.3, 0.21),
                        with_eigenvalues(0.8, 0.6, 1.01 * correction_eigenvalue_floor)}) {
    const Mat3 c = bounded_correction(m), inv = inverse(m, determinant(m));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_EQ(c(a, b), inv(a, b));
  }
}

TEST(BoundedCorrection, FloorsTheSmallEigenvalues) {
  const double floor = correction_eigenvalue_floor;
  const Mat3 m = with_eigenvalues(0.9, 0.03, 1e-4);
  const Mat3 expected = inverse(with_eigenvalues(0.9, floor, floor), determinant(with_eigenvalues(0.9, floor, floor)));
  EXPECT_LT(max_abs_difference(bounded_correction(m), expected), 1e-12);
  EXPECT_NEAR(largest_eigenvalue(bounded_correction(m)), 1.0 / floor, 1e-10);
}

TEST(BoundedCorrection, IsContinuousAcrossTheFloor) {
  const double floor = correction_eigenvalue_floor;
  const Mat3 above = bounded_correction(with_eigenvalues(0.7, 0.5, floor * (1 + 1e-9)));
  const Mat3 below = bounded_correction(with_eigenvalues(0.7, 0.5, floor * (1 - 1e-9)));
  EXPECT_LT(max_abs_difference(above, below), 1e-6);
}

TEST(BoundedCorrection, IsBoundedForDegenerateNeighbourhoods) {
  const double bound = 1.0 / correction_eigenvalue_floor;
  Mat3 rank_one{};
  rank_one(0, 0) = 0.04;  // one neighbour along x
  EXPECT_NEAR(largest_eigenvalue(bounded_correction(rank_one)), bound, 1e-12);
  EXPECT_NEAR(largest_eigenvalue(bounded_correction(Mat3{})), bound, 1e-12);
}

// Four neighbours at the corners of a square around particle 0, lifted out of their plane by ±ε:
// M's out-of-plane eigenvalue is O(ε²), so M⁻¹ amplifies a vertical velocity difference by O(1/ε²);
// the bounded correction by at most 1/λ_c.
TEST(BoundedCorrection, FragmentInAPlaneGetsABoundedVelocityGradient) {
  const sph::Kernel kernel(sph::KernelKind::wendland_c2, 1.3e-6);
  const double eps = 1e-3;
  sph::Particles p;
  p.resize(5);
  const Vec3 x[5] = {{0, 0, 0}, {1e-6, 1e-6, eps * 1e-6}, {-1e-6, 1e-6, -eps * 1e-6},
                     {-1e-6, -1e-6, eps * 1e-6}, {1e-6, -1e-6, -eps * 1e-6}};
  std::vector<double> volume(5, 1e-18);
  for (int i = 0; i < 5; ++i) {
    p.position[i] = x[i];
    p.mass[i] = 3.0e-15;
    p.density[i] = 3000.0;
  }
  p.velocity[1] = {0, 0, 1.0};  // one neighbour moves up at 1 m/s
  const std::vector<std::uint32_t> neighbours{1, 2, 3, 4};
  Mat3 c;
  const Mat3 l = sph::velocity_gradient(p, neighbours, volume, kernel, 0, &c);
  EXPECT_LE(largest_eigenvalue(c), 1.0 / correction_eigenvalue_floor * (1 + 1e-12));
  // M itself, by the definition M = Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij: its plain inverse amplifies
  // by far more than the bound.
  Mat3 m{};
  for (int j = 1; j < 5; ++j) {
    const Vec3 r = x[0] - x[j];
    const Vec3 grad = r * (kernel.gradient_factor(0.0) * kernel.gradient_shape(norm(r)));
    const Vec3 xji = x[j] - x[0];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m(a, b) += volume[j] * xji[a] * grad[b];
  }
  EXPECT_GT(largest_eigenvalue(inverse(m, determinant(m))), 100.0 / correction_eigenvalue_floor);
  // The vertical gradient ∂v_z/∂z seen through the bounded correction stays of the order of the
  // velocity difference over the spacing times 1/λ_c.
  EXPECT_GT(std::abs(l(2, 2)), 0.0);
  EXPECT_LT(std::abs(l(2, 2)), 1.0 / 1e-6 / correction_eigenvalue_floor);
}

}  // namespace
