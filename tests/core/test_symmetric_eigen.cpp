// may_have_positive_eigenvalue, the cheap test that spares compressive stresses the work, and
// positive_part, the closed-form tensile part, against the Jacobi eigen-decomposition.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/symmetric_eigen.hpp"

namespace {
using namespace scribesph;

double largest_eigenvalue(const SymTensor3& t) {
  const SymmetricEigen e = symmetric_eigen(t);
  return std::max({e.values.x, e.values.y, e.values.z});
}

TEST(PositiveEigenvalue, ClosedFormStates) {
  EXPECT_FALSE(may_have_positive_eigenvalue({-1e9, -1e9, -1e9, 0, 0, 0}));     // hydrostatic compression
  EXPECT_TRUE(may_have_positive_eigenvalue({1e6, 0, 0, 0, 0, 0}));              // uniaxial tension
  EXPECT_TRUE(may_have_positive_eigenvalue({0, 0, 0, 1e6, 0, 0}));              // pure shear: ±τ
  // Compression −p with shear τ < p: eigenvalues −p ± τ, all negative; Gershgorin alone cannot
  // tell (its disc reaches −p + 2τ > 0 for τ > p/2), Sylvester can.
  EXPECT_FALSE(may_have_positive_eigenvalue({-1e9, -1e9, -1e9, 0.7e9, 0.7e9, 0}));
  EXPECT_TRUE(may_have_positive_eigenvalue({-1e9, -1e9, -1e9, 0.8e9, 0.8e9, 0.8e9}));  // −p + 2τ > 0
}

TEST(PositiveEigenvalue, AgreesWithTheEigenvaluesOnRandomTensors) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> diag(-2e9, 0.3e9), shear(-1e9, 1e9);
  int tensile = 0, compressive = 0;
  for (int k = 0; k < 20000; ++k) {
    const SymTensor3 t{diag(rng), diag(rng), diag(rng), shear(rng), shear(rng), shear(rng)};
    const double lmax = largest_eigenvalue(t);
    if (std::fabs(lmax) < 1e-9 * 2e9) continue;  // on the boundary, up to round-off
    EXPECT_EQ(may_have_positive_eigenvalue(t), lmax > 0.0) << "largest eigenvalue " << lmax;
    (lmax > 0.0 ? tensile : compressive) += 1;
  }
  EXPECT_GT(tensile, 1000);
  EXPECT_GT(compressive, 1000);
}

// Σ_{λ>0} λ q qᵀ from the Jacobi eigenpairs: the reference.
SymTensor3 positive_part_by_jacobi(const SymTensor3& t) {
  const SymmetricEigen e = symmetric_eigen(t);
  SymTensor3 out{};
  for (int a = 0; a < 3; ++a) {
    if (e.values[a] <= 0.0) continue;
    const Vec3 q{e.vectors(0, a), e.vectors(1, a), e.vectors(2, a)};
    out += SymTensor3{q.x * q.x, q.y * q.y, q.z * q.z, q.x * q.y, q.y * q.z, q.x * q.z} * e.values[a];
  }
  return out;
}
double largest_entry(const SymTensor3& a) {
  return std::max({std::fabs(a.xx), std::fabs(a.yy), std::fabs(a.zz), std::fabs(a.xy), std::fabs(a.yz), std::fabs(a.xz)});
}
// Q diag(l) Qᵀ with Q the eigenvectors of a random tensor: a tensor with chosen eigenvalues.
SymTensor3 with_eigenvalues(const double (&l)[3], std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SymmetricEigen e = symmetric_eigen({u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)});
  SymTensor3 t{};
  for (int a = 0; a < 3; ++a) {
    const Vec3 q{e.vectors(0, a), e.vectors(1, a), e.vectors(2, a)};
    t += SymTensor3{q.x * q.x, q.y * q.y, q.z * q.z, q.x * q.y, q.y * q.z, q.x * q.z} * l[a];
  }
  return t;
}

TEST(PositivePart, ClosedFormStates) {
  const SymTensor3 tension{2e6, 0, 0, 0, 0, 0};
  EXPECT_EQ(positive_part(tension), tension);
  EXPECT_EQ(positive_part({-1e9, -2e9, -3e9, 0, 0, 0}), SymTensor3{});
  EXPECT_EQ(positive_part({1e9, 1e9, 1e9, 0, 0, 0}), (SymTensor3{1e9, 1e9, 1e9, 0, 0, 0}));
  // Pure shear τ: eigenvalues ±τ, the positive one along (1, 1, 0)/√2: τ/2 [[1, 1, 0], [1, 1, 0], [0, 0, 0]].
  const SymTensor3 shear = positive_part({0, 0, 0, 4e8, 0, 0});
  const SymTensor3 want{2e8, 2e8, 0, 2e8, 0, 0};
  EXPECT_LT(largest_entry(shear - want), 1e-15 * 4e8);
}

TEST(PositivePart, AgreesWithTheJacobiEigenpairs) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_random = 0.0, worst_degenerate = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const SymTensor3 t = SymTensor3{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)} * 1e9;
    worst_random = std::max(worst_random, largest_entry(positive_part(t) - positive_part_by_jacobi(t)) / largest_entry(t));
    // Close and equal eigenvalues, and eigenvalues near zero: the hard cases of the closed form.
    double l[3] = {u(rng), u(rng), u(rng)};
    switch (k % 4) {
      case 0: l[1] = l[0] * (1.0 + 1e-9 * u(rng)); break;
      case 1: l[1] = l[0]; l[2] = l[0] + 1e-12 * u(rng); break;
      case 2: l[0] = 1e-9 * u(rng); break;
      default: l[0] = 1e-6 * u(rng); l[1] = -l[0]; break;
    }
    const SymTensor3 d = with_eigenvalues(l, rng) * 1e9;
    worst_degenerate =
        std::max(worst_degenerate, largest_entry(positive_part(d) - positive_part_by_jacobi(d)) / largest_entry(d));
  }
  EXPECT_LT(worst_random, 1e-13);
  EXPECT_LT(worst_degenerate, 1e-12);
}

}  // namespace
