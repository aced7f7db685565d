// may_have_positive_eigenvalue: the cheap test that spares the eigen-decomposition of compressive
// stresses, against the eigenvalues themselves.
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

}  // namespace
