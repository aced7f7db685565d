// Kernels: normalisation ∫W dV = 1, the gradient factor against a finite difference of W, and the
// lattice sums that the SPH approximations rely on (Σ V_j W_ij ≈ 1, Σ V_j ∇W_ij = 0 by symmetry,
// Σ V_j (x_j − x_i) ⊗ ∇W_ij ≈ I in the interior).
#include <gtest/gtest.h>

#include <cmath>

#include "sph/kernel.hpp"

namespace {
using scribesph::sph::Kernel;
using scribesph::sph::KernelKind;
constexpr double pi = 3.14159265358979323846;

class KernelTest : public ::testing::TestWithParam<KernelKind> {};

TEST_P(KernelTest, IntegratesToOne) {
  // ∫ W dV = ∫_0^{2h} 4π r² W(r) dr, by composite Simpson's rule on 4000 intervals.
  const Kernel k(GetParam(), 1.3e-6);
  const int n = 4000;
  const double b = k.support_radius(), dr = b / n;
  double s = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * dr;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    s += w * 4.0 * pi * r * r * k.value(r);
  }
  EXPECT_NEAR(s * dr / 3.0, 1.0, 1e-9);
}

TEST_P(KernelTest, GradientFactorIsDerivativeOverR) {
  const Kernel k(GetParam(), 1.0);
  for (double r = 0.05; r < 2.0; r += 0.0737) {
    const double e = 1e-6;
    const double dwdr = (k.value(r + e) - k.value(r - e)) / (2 * e);
    EXPECT_NEAR(k.gradient_factor(r) * r, dwdr, 1e-7 * std::max(1.0, std::fabs(dwdr))) << "r = " << r;
  }
  EXPECT_EQ(k.value(2.0), 0.0);
  EXPECT_EQ(k.gradient_factor(2.0), 0.0);
  EXPECT_TRUE(std::isfinite(k.gradient_factor(0.0)));
}

TEST_P(KernelTest, GradientShapeIsFactorOverItsValueAtZero) {
  const Kernel k(GetParam(), 1.3e-6);
  const double f0 = k.gradient_factor(0.0);
  EXPECT_EQ(k.gradient_shape(0.0), 1.0);
  for (double q = 0.0; q < 2.0; q += 0.0737) {
    const double r = q * 1.3e-6;
    EXPECT_NEAR(k.gradient_shape(r) * f0, k.gradient_factor(r), 1e-14 * std::fabs(f0)) << "q = " << q;
  }
  EXPECT_EQ(k.gradient_shape(2.6e-6), 0.0);
}

// Lattice sums on an infinite cubic lattice of spacing Δp: quadratures of ∫W dV = 1 and of
// ∫ (x' − x) ⊗ ∇W dV' = I. Their error is a lattice-quadrature error that vanishes as h/Δp grows:
// about 2 % at the default h = 1.3 Δp, below 0.1 % at h = 2 Δp. The gradient sum vanishes exactly by
// symmetry.
void check_lattice_sums(KernelKind kind, double h_over_dp, double tolerance) {
  const double dp = 1.0;
  const Kernel k(kind, h_over_dp * dp);
  const double vol = dp * dp * dp;
  double sum_w = 0.0;
  double m[3][3] = {};
  double g[3] = {};
  const int nmax = static_cast<int>(2.0 * h_over_dp) + 1;
  for (int a = -nmax; a <= nmax; ++a)
    for (int b = -nmax; b <= nmax; ++b)
      for (int c = -nmax; c <= nmax; ++c) {
        const double x[3] = {a * dp, b * dp, c * dp};  // x_j − x_i
        const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        sum_w += vol * k.value(r);
        // ∇_i W_ij = F (x_i − x_j) = −F x
        const double f = k.gradient_factor(r);
        for (int p = 0; p < 3; ++p) {
          g[p] += vol * (-f * x[p]);
          for (int q = 0; q < 3; ++q) m[p][q] += vol * x[p] * (-f * x[q]);
        }
      }
  EXPECT_NEAR(sum_w, 1.0, tolerance) << "h/dp = " << h_over_dp;
  for (int p = 0; p < 3; ++p) {
    EXPECT_NEAR(g[p], 0.0, 1e-12);
    for (int q = 0; q < 3; ++q) EXPECT_NEAR(m[p][q], p == q ? 1.0 : 0.0, tolerance) << p << q;
  }
}

TEST_P(KernelTest, LatticeSumsAtDefaultSmoothing) { check_lattice_sums(GetParam(), 1.3, 0.03); }
TEST_P(KernelTest, LatticeSumsConvergeWithSmoothing) { check_lattice_sums(GetParam(), 2.0, 1e-3); }

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest,
                         ::testing::Values(KernelKind::wendland_c2, KernelKind::cubic_spline));

}  // namespace
