// JH-2's point-wise pieces (src/material/jh2.hpp) against values worked out by hand from the
// equations of SPEC.md ("JH-2 as we implement it") with the paper's Table 1 for the SiC matrix:
//   A = 0.96, B = 0.35, C = 0.09, M = 1, N = 0.65, EPSI = 1/s, SFMAX = 0.132, BETA = 1,
//   D1 = 0.48, D2 = 0.48, HEL = 11.7 GPa, PHEL = 7 GPa, K1 = 220 GPa, K2 = 361 GPa, K3 = 0,
//   rho0 = 3163 kg/m^3, G = 170 GPa, T = 0.75 GPa.
// Hence sigma_HEL = 1.5 (11.7 - 7) GPa = 7.05 GPa and T* = 0.75 / 7 = 3/28.
// The constants are written out here, not taken from the preset, so that a wrong preset fails too.
#include <gtest/gtest.h>

#include <cmath>

#include "material/jh2.hpp"

namespace {
namespace jh2 = scribesph::material::jh2;
using scribesph::SymTensor3;

constexpr double A = 0.96, B = 0.35, C = 0.09, M = 1.0, N = 0.65, EPSI = 1.0, SFMAX = 0.132;
constexpr double D1 = 0.48, D2 = 0.48, K1 = 220e9, K2 = 361e9, K3 = 0.0;
constexpr double PHEL = 7e9, G = 170e9, T = 0.75e9, RHO0 = 3163.0;
constexpr double SIGMA_HEL = 7.05e9;
constexpr double T_STAR = 0.75 / 7.0;

// Relative comparison for values of any magnitude.
void expect_rel(double actual, double expected, double tol = 1e-12) {
  EXPECT_NEAR(actual, expected, tol * std::abs(expected) + 1e-300) << "expected " << expected;
}

TEST(Jh2Eos, CompressionUsesAllThreeTerms) {
  // mu = 0.01: P = 220e9 * 0.01 + 361e9 * 1e-4 + 0 = 2.2e9 + 0.0361e9 = 2.2361e9 Pa.
  expect_rel(jh2::eos_pressure(0.01, 0.0, K1, K2, K3), 2.2361e9);
  // With K3 = 50 GPa at mu = 0.1: 22e9 + 361e9 * 0.01 + 50e9 * 0.001 = 22 + 3.61 + 0.05 = 25.66 GPa.
  expect_rel(jh2::eos_pressure(0.1, 0.0, K1, K2, 50e9), 25.66e9);
  // The bulking pressure adds: 2.2361e9 + 0.1e9 = 2.3361e9.
  expect_rel(jh2::eos_pressure(0.01, 0.1e9, K1, K2, K3), 2.3361e9);
}

TEST(Jh2Eos, TensionUsesOnlyK1) {
  // mu = -0.01 <= 0: P = K1 mu = -2.2e9 (with the K2 term it would be -2.1639e9).
  expect_rel(jh2::eos_pressure(-0.01, 0.0, K1, K2, K3), -2.2e9);
  // K3 is ignored in tension too.
  expect_rel(jh2::eos_pressure(-0.01, 0.0, K1, K2, 1e12), -2.2e9);
  // With bulking 0.1 GPa: -2.2e9 + 0.1e9 = -2.1e9.
  expect_rel(jh2::eos_pressure(-0.01, 0.1e9, K1, K2, K3), -2.1e9);
  // mu = 0 exactly is on the tension branch: P = dP.
  EXPECT_EQ(jh2::eos_pressure(0.0, 0.0, K1, K2, K3), 0.0);
}

TEST(Jh2TensileLimit, WithoutAndWithDamage) {
  // Limit -T (1 - D): D = 0 -> -0.75 GPa; D = 0.6 -> -0.3 GPa; D = 1 -> 0.
  expect_rel(jh2::limit_tension(-2.2e9, T, 0.0), -0.75e9);
  expect_rel(jh2::limit_tension(-2.2e9, T, 0.6), -0.3e9);
  EXPECT_EQ(jh2::limit_tension(-2.2e9, T, 1.0), 0.0);
  // A trial pressure inside the limit is kept: -0.22 GPa > -0.75 GPa ...
  expect_rel(jh2::limit_tension(-0.22e9, T, 0.0), -0.22e9);
  // ... but not once D = 0.8 shrinks the limit to -0.75 * 0.2 = -0.15 GPa.
  expect_rel(jh2::limit_tension(-0.22e9, T, 0.8), -0.15e9);
  // Compression is never limited.
  expect_rel(jh2::limit_tension(5e9, T, 0.5), 5e9);
}

TEST(Jh2RateFactor, BelowAtAndAboveReferenceRate) {
  // At or below EPSI the factor is exactly 1 (no weakening at slow rates).
  EXPECT_EQ(jh2::rate_factor(0.5, C, EPSI), 1.0);
  EXPECT_EQ(jh2::rate_factor(1.0, C, EPSI), 1.0);
  EXPECT_EQ(jh2::rate_factor(0.0, C, EPSI), 1.0);
  // eps_rate = e^2: R = 1 + 0.09 * 2 = 1.18.
  expect_rel(jh2::rate_factor(std::exp(2.0), C, EPSI), 1.18);
  // eps_rate = 1e4: R = 1 + 0.09 * 4 ln 10 = 1 + 0.36 * 2.302585093 = 1.828930634.
  expect_rel(jh2::rate_factor(1e4, C, EPSI), 1.0 + 0.36 * std::log(10.0));
  EXPECT_NEAR(jh2::rate_factor(1e4, C, EPSI), 1.828930634, 1e-9);
  // EPSI = 10/s: R(1e4) = 1 + 0.09 ln 1e3 = 1 + 0.27 ln 10 = 1.621697975.
  EXPECT_NEAR(jh2::rate_factor(1e4, C, 10.0), 1.621697975, 1e-9);
}

TEST(Jh2RateFactor, EquivalentStrainRateOfThePaths) {
  // Uniaxial d = diag(-3, 0, 0): dev = (-2, 1, 1), dev:dev = 6, sqrt(2/3 * 6) = 2.
  expect_rel(jh2::equivalent_strain_rate(SymTensor3{-3, 0, 0, 0, 0, 0}), 2.0);
  // Pure shear d_xy = 1.5: dev:dev = 2 * 1.5^2 = 4.5, sqrt(2/3 * 4.5) = sqrt(3) (= gamma_rate / sqrt 3).
  expect_rel(jh2::equivalent_strain_rate(SymTensor3{0, 0, 0, 1.5, 0, 0}), std::sqrt(3.0));
  // Hydrostatic: no deviator, no rate.
  EXPECT_NEAR(jh2::equivalent_strain_rate(SymTensor3{-1, -1, -1, 0, 0, 0}), 0.0, 1e-15);
}

TEST(Jh2Strength, IntactAtSeveralPressures) {
  // P = 6.25 GPa: P* + T* = 6.25/7 + 0.75/7 = 1, sigma*_i = A = 0.96, sigma_i = 0.96 * 7.05 = 6.768 GPa.
  expect_rel(SIGMA_HEL * jh2::intact_strength(6.25e9 / PHEL, T_STAR, A, N, 1.0), 6.768e9);
  // P = 27.25 GPa: P* + T* = 28/7 = 4, 4^0.65 = 2^1.3 = 2.462288827, sigma_i = 6.768 * 2.462288827 GPa
  // = 16.66477 GPa.
  expect_rel(SIGMA_HEL * jh2::intact_strength(27.25e9 / PHEL, T_STAR, A, N, 1.0),
             6.768e9 * std::pow(2.0, 1.3));
  EXPECT_NEAR(SIGMA_HEL * jh2::intact_strength(27.25e9 / PHEL, T_STAR, A, N, 1.0), 16.66477e9, 1e4);
  // P = 0: sigma*_i = 0.96 (3/28)^0.65 = 0.96 exp(0.65 * -2.233592) = 0.96 * 0.234140 = 0.224775.
  EXPECT_NEAR(jh2::intact_strength(0.0, T_STAR, A, N, 1.0), 0.96 * std::pow(3.0 / 28.0, 0.65), 1e-15);
  EXPECT_NEAR(jh2::intact_strength(0.0, T_STAR, A, N, 1.0), 0.224775, 1e-6);
  // P = -T: P* + T* = 0 -> 0; beyond it (P = -1 GPa) still 0, never NaN.
  EXPECT_EQ(jh2::intact_strength(-0.75e9 / PHEL, T_STAR, A, N, 1.0), 0.0);
  EXPECT_EQ(jh2::intact_strength(-1e9 / PHEL, T_STAR, A, N, 1.0), 0.0);
  // The rate factor multiplies: R = 1.18 at P* + T* = 1 -> 0.96 * 1.18 = 1.1328.
  expect_rel(jh2::intact_strength(6.25e9 / PHEL, T_STAR, A, N, 1.18), 1.1328);
}

TEST(Jh2Strength, FracturedAtSeveralPressures) {
  // P = 1.4 GPa: P* = 0.2, B P* = 0.07 < 0.132, sigma_f = 0.07 * 7.05 GPa = 0.4935 GPa.
  expect_rel(SIGMA_HEL * jh2::fractured_strength(1.4e9 / PHEL, B, M, 1.0, SFMAX), 0.4935e9);
  // P = 7 GPa: B P* = 0.35 > 0.132: capped, 0.132 * 7.05 GPa = 0.9306 GPa.
  expect_rel(SIGMA_HEL * jh2::fractured_strength(1.0, B, M, 1.0, SFMAX), 0.9306e9);
  // P <= 0: no fractured strength.
  EXPECT_EQ(jh2::fractured_strength(0.0, B, M, 1.0, SFMAX), 0.0);
  EXPECT_EQ(jh2::fractured_strength(-0.1, B, M, 1.0, SFMAX), 0.0);
  // M = 2: B P*^2 = 0.35 * 0.04 = 0.014 at P* = 0.2.
  expect_rel(jh2::fractured_strength(0.2, B, 2.0, 1.0, SFMAX), 0.014);
}

TEST(Jh2Strength, FractureCapAppliesAfterTheRateFactor) {
  // P = 2.1 GPa, P* = 0.3: B P* = 0.105, under the cap without rate effect.
  expect_rel(jh2::fractured_strength(0.3, B, M, 1.0, SFMAX), 0.105);
  // R = 1.2: 0.105 * 1.2 = 0.126 < 0.132, still uncapped.
  expect_rel(jh2::fractured_strength(0.3, B, M, 1.2, SFMAX), 0.126);
  // eps_rate = 1e3: R = 1 + 0.09 ln 1000 = 1.621698; 0.105 R = 0.170278 > 0.132: capped at 0.132.
  // (Capping before the rate factor would give 0.105 R = 0.170278 instead.)
  const double r = jh2::rate_factor(1e3, C, EPSI);
  EXPECT_NEAR(r, 1.621698, 1e-6);
  EXPECT_EQ(jh2::fractured_strength(0.3, B, M, r, SFMAX), SFMAX);
}

TEST(Jh2Strength, MixtureByDamage) {
  // sigma_y = sigma_HEL [(1 - D) sigma*_i + D sigma*_f]; D = 0.25, sigma*_i = 0.96, sigma*_f = 0.132:
  // 7.05e9 (0.72 + 0.033) = 7.05e9 * 0.753 = 5.30865e9.
  expect_rel(jh2::strength(SIGMA_HEL, 0.25, 0.96, 0.132), 5.30865e9);
}

TEST(Jh2Damage, FailureStrain) {
  // P* + T* = 1: eps_f = D1 = 0.48.
  expect_rel(jh2::failure_strain(6.25e9 / PHEL, T_STAR, D1, D2), 0.48);
  // P* + T* = 4: eps_f = 0.48 * 4^0.48 = 0.48 * 2^0.96 = 0.48 * 1.945310 = 0.933749.
  expect_rel(jh2::failure_strain(27.25e9 / PHEL, T_STAR, D1, D2), 0.48 * std::pow(2.0, 0.96));
  EXPECT_NEAR(jh2::failure_strain(27.25e9 / PHEL, T_STAR, D1, D2), 0.933749, 1e-6);
  // D2 = 0: eps_f = D1 at every pressure.
  expect_rel(jh2::failure_strain(3.0, T_STAR, D1, 0.0), 0.48);
}

TEST(Jh2Bulking, IncrementFormula) {
  // dP_{n+1} = -K1 mu + sqrt((K1 mu + dP_n)^2 + 2 beta K1 dU). mu = 0.01, dP_n = 0, beta = 1,
  // dU = 1e6 J/m^3: -2.2e9 + sqrt(4.84e18 + 2 * 220e9 * 1e6 = 0.44e18) = -2.2e9 + sqrt(5.28e18)
  // = -2.2e9 + 2.2978251e9 = 0.0978251e9 Pa.
  expect_rel(jh2::bulking_pressure(0.01, 0.0, K1, 1.0, 1e6), -2.2e9 + std::sqrt(5.28e18));
  EXPECT_NEAR(jh2::bulking_pressure(0.01, 0.0, K1, 1.0, 1e6), 0.0978251e9, 1e3);
  // beta = 0: no conversion, dP stays at dP_n = 0.05 GPa: -2.2e9 + sqrt(2.25e9^2) = 0.05e9.
  expect_rel(jh2::bulking_pressure(0.01, 0.05e9, K1, 0.0, 1e6), 0.05e9, 1e-9);
  // With dP_n = 0.05 GPa, beta = 0.5: -2.2e9 + sqrt(2.25e9^2 + 2 * 0.5 * 220e9 * 1e6)
  // = -2.2e9 + sqrt(5.0625e18 + 0.22e18) = -2.2e9 + sqrt(5.2825e18) = 0.098369 GPa.
  expect_rel(jh2::bulking_pressure(0.01, 0.05e9, K1, 0.5, 1e6), -2.2e9 + std::sqrt(5.2825e18), 1e-9);
  EXPECT_NEAR(jh2::bulking_pressure(0.01, 0.05e9, K1, 0.5, 1e6), 0.098369e9, 1e3);
  // Lost energy U = sigma^2 / 6G: from 6 GPa to 3 GPa with G = 170 GPa: (36 - 9)e18 / 1.02e12
  // = 2.6470588e7 J/m^3.
  expect_rel(jh2::elastic_energy_loss(6e9, 3e9, G), 27e18 / 1.02e12);
}

TEST(Jh2SoundSpeed, FromTheEosTangent) {
  // mu = 0: sqrt((220e9 + 4/3 170e9) / 3163) = sqrt(446.667e9 / 3163) = 11883.4 m/s.
  expect_rel(jh2::sound_speed(0.0, K1, K2, K3, G, RHO0), std::sqrt((220e9 + 4.0 / 3.0 * 170e9) / 3163.0));
  EXPECT_NEAR(jh2::sound_speed(0.0, K1, K2, K3, G, RHO0), 11883.4, 0.1);
  // mu = 0.1: K1 + 2 K2 mu + 3 K3 mu^2 = 220 + 72.2 = 292.2 GPa.
  expect_rel(jh2::sound_speed(0.1, K1, K2, K3, G, RHO0), std::sqrt((292.2e9 + 4.0 / 3.0 * 170e9) / 3163.0));
  // mu < 0: the EOS is K1 mu, tangent K1 (K2 does not soften tension).
  expect_rel(jh2::sound_speed(-0.1, K1, K2, K3, G, RHO0), std::sqrt((220e9 + 4.0 / 3.0 * 170e9) / 3163.0));
}

}  // namespace
