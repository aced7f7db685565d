// One JH-2 update (the SPEC's 11 steps) and short paths, against values derived by hand from the
// SPEC's equations with Table 1 (SiC matrix unless said: sigma_HEL = 7.05 GPa, T* = 3/28,
// G = 170 GPa, K1 = 220 GPa, K2 = 361 GPa, rho0 = 3163 kg/m^3; see test_jh2_pointwise.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "material/jh2.hpp"
#include "material/registry.hpp"
#include "verify/check_expectations.hpp"
#include "verify/jh2_paths.hpp"
#include "verify/problems.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::material;

constexpr double PHEL = 7e9, G = 170e9, K1 = 220e9, K2 = 361e9, T = 0.75e9, RHO0 = 3163.0;
constexpr double SIGMA_HEL = 7.05e9, T_STAR = 0.75 / 7.0;
const double SQRT3 = std::sqrt(3.0);

Jh2Model preset(const std::string& name, const std::vector<Override>& overrides = {}) {
  return Jh2Model(Jh2Parameters::from(resolve_parameters("jh2", name, overrides, "test")));
}

void expect_rel(double actual, double expected, double tol = 1e-11) {
  EXPECT_NEAR(actual, expected, tol * std::abs(expected) + 1e-6) << "expected " << expected;
}

PointIncrement increment(SymTensor3 d, double dt, double density, Spin w = {}) {
  PointIncrement inc;
  inc.rate_of_deformation = d;
  inc.spin = w;
  inc.dt = dt;
  inc.density = density;
  return inc;
}

// One step of uniaxial strain from rest, far past the strength, at mu = 0.02 (the density is given
// independently of d, as the solver does).
//   P = K1 mu + K2 mu^2 = 4.4e9 + 0.1444e9 = 4.5444 GPa; P* = 0.649200, P* + T* = 5.2944/7 = 0.756343.
//   d = diag(-1000, 0, 0)/s, dt = 1e-4 s: s_tr = 2G dt dev(d) = 340e9 * 0.1 * (-2/3, 1/3, 1/3)
//   = (-22.667, 11.333, 11.333) GPa, sigma_tr = 2G * 0.1 = 34 GPa.
//   eps_rate = 2/3 * 1000 = 666.67/s: R = 1 + 0.09 ln 666.67 = 1.585206.
//   sigma*_i = 0.96 * 0.756343^0.65 * R = 0.96 * 0.834002 * 1.585206 = 1.269183; sigma_y = 8.94774 GPa.
//   s = s_tr sigma_y / sigma_tr = sigma_y (-2/3, 1/3, 1/3); d_eps_p = (34 - 8.94774) / 510 = 0.0491221.
//   eps_f = 0.48 * 0.756343^0.48 = 0.419784; D = 0.0491221 / 0.419784 = 0.117017.
//   sigma*_f = min(0.35 * 0.6492 * R, 0.132) = 0.132.
//   sigma_y(D) = 7.05e9 [(1 - D) 1.269168 + 0.132 D]; dU = (sigma_y(0)^2 - sigma_y(D)^2) / 6G;
//   dP = -K1 mu + sqrt((K1 mu)^2 + 2 K1 dU).
struct UniaxialStep {
  double mu = 0.02;
  double pressure = 220e9 * 0.02 + 361e9 * 0.0004;
  double x = pressure / PHEL + T_STAR;
  double rate = 1.0 + 0.09 * std::log(2.0 / 3.0 * 1000.0);
  double intact = 0.96 * std::pow(x, 0.65) * rate;
  double sigma_y = SIGMA_HEL * intact;
  double trial = 2.0 * G * 0.1;
  double dep = (trial - sigma_y) / (3.0 * G);
  double damage = dep / (0.48 * std::pow(x, 0.48));
  double sigma_y_after = SIGMA_HEL * ((1.0 - damage) * intact + damage * 0.132);
  double du = (sigma_y * sigma_y - sigma_y_after * sigma_y_after) / (6.0 * G);
  double bulking = -K1 * mu + std::sqrt(K1 * mu * K1 * mu + 2.0 * K1 * du);
  PointIncrement inc = increment(SymTensor3{-1000.0, 0, 0, 0, 0, 0}, 1e-4, RHO0 * 1.02);
};

TEST(Jh2Update, RadialReturnInUniaxialStrain) {
  const Jh2Model model = preset("sic_matrix");
  const UniaxialStep e;
  EXPECT_NEAR(e.sigma_y, 8.94774e9, 1e4);  // the hand value above
  EXPECT_NEAR(e.damage, 0.117017, 1e-6);

  PointState s;
  const PointUpdate u = model.update(s, e.inc);
  expect_rel(u.strength, e.sigma_y);
  expect_rel(u.plastic_strain_increment, e.dep);
  expect_rel(s.effective_plastic_strain, e.dep);
  expect_rel(s.damage, e.damage);
  // The pressure of this step uses dP_n = 0; the new dP is kept for the next step.
  expect_rel(s.pressure, e.pressure);
  expect_rel(s.bulking_pressure, e.bulking);
  EXPECT_GT(s.bulking_pressure, 0.0);
  const SymTensor3 sigma = s.stress();
  expect_rel(sigma.xx, -2.0 / 3.0 * e.sigma_y - e.pressure);
  expect_rel(sigma.yy, 1.0 / 3.0 * e.sigma_y - e.pressure);
  expect_rel(sigma.zz, 1.0 / 3.0 * e.sigma_y - e.pressure);
  EXPECT_EQ(sigma.xy, 0.0);
  // The returned stress lies on the strength surface.
  expect_rel(von_mises(sigma), e.sigma_y);
  EXPECT_FALSE(s.failed);

  // Next step with d = 0: the bulking pressure now adds to the EOS pressure, P2 = P + dP. The
  // strength drops (R = 1 without rate, D = 0.117), so the point, still at sigma_y, flows again:
  // sigma_y2 = 7.05e9 [(1 - D) 0.96 (P2* + T*)^0.65 + D min(0.35 P2*, 0.132)],
  // d_eps_p2 = (sigma_y - sigma_y2) / 3G.
  const PointUpdate u2 = model.update(s, increment({}, 1e-4, RHO0 * 1.02));
  const double p2 = e.pressure + e.bulking;
  expect_rel(s.pressure, p2);
  const double sigma_y2 = SIGMA_HEL * ((1.0 - e.damage) * 0.96 * std::pow(p2 / PHEL + T_STAR, 0.65) +
                                       e.damage * std::min(0.35 * p2 / PHEL, 0.132));
  expect_rel(u2.strength, sigma_y2);
  expect_rel(u2.plastic_strain_increment, (e.sigma_y - sigma_y2) / (3.0 * G), 1e-9);
}

TEST(Jh2Update, RadialReturnInPureShearWithDamage) {
  // mu = 0.01: P = 2.2361 GPa, P* = 0.319443, P* + T* = 2.9861/7 = 0.426586; D_n = 0.2.
  // d_xy = 500/s, dt = 1e-4: s_tr,xy = 2G * 0.05 = 17 GPa, sigma_tr = sqrt(3/2 * 2 * 17^2) = 17 sqrt 3
  // = 29.4449 GPa. eps_rate = sqrt(2/3 * 2 * 500^2) = 577.350/s, R = 1 + 0.09 ln 577.35 = 1.572262.
  // sigma*_i = 0.96 * 0.426586^0.65 * R = 0.96 * 0.574783 * 1.572260 = 0.867561;
  // sigma*_f = min(0.35 * 0.319443 * R = 0.17579, 0.132) = 0.132;
  // sigma_y = 7.05e9 (0.8 * 0.867561 + 0.2 * 0.132) = 5.07916 GPa; s_xy = sigma_y / sqrt 3;
  // d_eps_p = (29.4449 - 5.07916) / 510 = 0.0477759; eps_f = 0.48 * 0.426586^0.48 = 0.318892;
  // D = 0.2 + 0.149818 = 0.349818.
  const Jh2Model model = preset("sic_matrix");
  const double p = 220e9 * 0.01 + 361e9 * 1e-4;
  const double x = p / PHEL + T_STAR;
  const double rate = 1.0 + 0.09 * std::log(500.0 * std::sqrt(4.0 / 3.0));
  const double intact = 0.96 * std::pow(x, 0.65) * rate;
  const double sigma_y = SIGMA_HEL * (0.8 * intact + 0.2 * 0.132);
  const double trial = 17e9 * SQRT3;
  const double dep = (trial - sigma_y) / (3.0 * G);
  const double damage = 0.2 + dep / (0.48 * std::pow(x, 0.48));
  EXPECT_NEAR(sigma_y, 5.07916e9, 1e4);
  EXPECT_NEAR(damage, 0.349818, 1e-6);

  PointState s;
  s.damage = 0.2;
  const PointUpdate u = model.update(s, increment(SymTensor3{0, 0, 0, 500.0, 0, 0}, 1e-4, RHO0 * 1.01));
  expect_rel(u.strength, sigma_y);
  expect_rel(u.plastic_strain_increment, dep);
  expect_rel(s.damage, damage);
  expect_rel(s.pressure, p);
  expect_rel(s.deviatoric_stress.xy, sigma_y / SQRT3);
  EXPECT_NEAR(s.deviatoric_stress.xx, 0.0, 1e-3);
  EXPECT_NEAR(s.deviatoric_stress.yz, 0.0, 1e-3);
  // Bulking from D = 0.2 to 0.349819 at the same P and R.
  const double after = SIGMA_HEL * ((1.0 - damage) * intact + damage * 0.132);
  const double du = (sigma_y * sigma_y - after * after) / (6.0 * G);
  expect_rel(s.bulking_pressure, -K1 * 0.01 + std::sqrt(K1 * 0.01 * K1 * 0.01 + 2.0 * K1 * du), 1e-9);
}

TEST(Jh2Update, ElasticStepBelowTheStrength) {
  // A small step stays elastic: s = 2G dt dev(d), no plastic strain, no damage, no bulking.
  const Jh2Model model = preset("sic_matrix");
  PointState s;
  const PointUpdate u = model.update(s, increment(SymTensor3{0, 0, 0, 1.0, 0, 0}, 1e-3, RHO0 * 1.01));
  expect_rel(s.deviatoric_stress.xy, 2.0 * G * 1e-3);
  EXPECT_EQ(u.plastic_strain_increment, 0.0);
  EXPECT_EQ(s.damage, 0.0);
  EXPECT_EQ(s.bulking_pressure, 0.0);
  // Sound speed at mu = 0.01: sqrt((K1 + 2 K2 mu + 4G/3) / rho0).
  expect_rel(u.sound_speed, std::sqrt((K1 + 2.0 * K2 * 0.01 + 4.0 / 3.0 * G) / RHO0));
}

TEST(Jh2Update, TensileLimitInTheUpdate) {
  // rho = 0.99 rho0: mu = -0.01, P_tr = K1 mu = -2.2 GPa, limited to -T = -0.75 GPa (D = 0) or
  // -T (1 - 0.5) = -0.375 GPa (D = 0.5).
  const Jh2Model model = preset("sic_matrix");
  PointState s;
  model.update(s, increment({}, 1e-9, RHO0 * 0.99));
  expect_rel(s.pressure, -0.75e9);
  PointState damaged;
  damaged.damage = 0.5;
  model.update(damaged, increment({}, 1e-9, RHO0 * 0.99));
  expect_rel(damaged.pressure, -0.375e9);
  // mu = -0.001: P_tr = -0.22 GPa is inside the limit and kept.
  PointState mild;
  model.update(mild, increment({}, 1e-9, RHO0 * 0.999));
  expect_rel(mild.pressure, -0.22e9, 1e-9);
  EXPECT_FALSE(s.failed || damaged.failed || mild.failed);
}

TEST(Jh2Failure, TensileCriterionWhenFsNegative) {
  // FS < 0 (step 2): fails when P_tr / PHEL + T* < 0, i.e. P_tr < -T. At mu = -0.01, P_tr = -2.2 GPa
  // < -0.75 GPa: failed, s = 0, P = max(P_EOS, 0) = 0.
  const Jh2Model tensile = preset("sic_matrix", {{"FS", "-0.2"}});
  PointState s;
  s.deviatoric_stress = SymTensor3{1e8, -1e8, 0, 5e7, 0, 0};
  const PointUpdate u = tensile.update(s, increment({}, 1e-9, RHO0 * 0.99));
  EXPECT_TRUE(s.failed);
  EXPECT_EQ(s.pressure, 0.0);
  EXPECT_EQ(s.deviatoric_stress, SymTensor3{});
  EXPECT_EQ(u.strength, 0.0);
  // At mu = -0.001, P_tr = -0.22 GPa > -T: intact.
  PointState mild;
  tensile.update(mild, increment({}, 1e-9, RHO0 * 0.999));
  EXPECT_FALSE(mild.failed);
  // FS < 0 never fails by plastic strain: a point with eps_p = 5 keeps going.
  PointState strained;
  strained.effective_plastic_strain = 5.0;
  tensile.update(strained, UniaxialStep{}.inc);
  EXPECT_FALSE(strained.failed);
  // FS = +0.2 and FS = 0 do not fail in tension: the pressure is only limited to -T.
  for (const char* fs : {"0.2", "0"}) {
    const Jh2Model model = preset("sic_matrix", {{"FS", fs}});
    PointState t;
    model.update(t, increment({}, 1e-9, RHO0 * 0.99));
    EXPECT_FALSE(t.failed) << "FS = " << fs;
    expect_rel(t.pressure, -0.75e9);
  }
}

TEST(Jh2Failure, PlasticStrainCriterionWhenFsPositive) {
  // FS > 0 (step 10): eps_p = 0.19 + 0.0491223 (the uniaxial step above) = 0.239 > 0.2: failed;
  // s = 0, P = max(P_EOS, 0) = 4.5444 GPa; damage and eps_p still updated.
  const UniaxialStep e;
  const Jh2Model model = preset("sic_matrix");  // FS = 0.2
  PointState s;
  s.effective_plastic_strain = 0.19;
  const PointUpdate u = model.update(s, e.inc);
  EXPECT_TRUE(s.failed);
  EXPECT_EQ(s.deviatoric_stress, SymTensor3{});
  expect_rel(s.pressure, e.pressure);
  expect_rel(s.effective_plastic_strain, 0.19 + e.dep);
  expect_rel(s.damage, e.damage);
  expect_rel(u.strength, e.sigma_y);
  // The same step under FS = 0.3 (0.239 < 0.3) or FS = 0 (off) does not fail.
  for (const char* fs : {"0.3", "0"}) {
    const Jh2Model other = preset("sic_matrix", {{"FS", fs}});
    PointState t;
    t.effective_plastic_strain = 0.19;
    other.update(t, e.inc);
    EXPECT_FALSE(t.failed) << "FS = " << fs;
  }
}

TEST(Jh2Failure, FailedPointCarriesNoShearAndNoTension) {
  const Jh2Model model = preset("sic_matrix");
  PointState s;
  s.failed = true;
  s.damage = 0.7;
  s.effective_plastic_strain = 0.25;
  s.bulking_pressure = 0.1e9;
  s.deviatoric_stress = SymTensor3{1e9, 0, -1e9, 0, 0, 0};
  // Compression at mu = 0.01 with shear loading: s = 0, P = P_EOS = 2.2361 + 0.1 GPa.
  const PointUpdate u =
      model.update(s, increment(SymTensor3{-100, 0, 0, 100, 0, 0}, 1e-6, RHO0 * 1.01, Spin{50, 0, 0}));
  EXPECT_EQ(s.deviatoric_stress, SymTensor3{});
  expect_rel(s.pressure, 2.3361e9);
  EXPECT_EQ(u.strength, 0.0);
  EXPECT_EQ(u.plastic_strain_increment, 0.0);
  EXPECT_EQ(s.damage, 0.7);
  EXPECT_EQ(s.effective_plastic_strain, 0.25);
  EXPECT_TRUE(s.failed);
  // Tension at mu = -0.01: K1 mu + dP = -2.1 GPa -> P = 0 (no tension).
  model.update(s, increment({}, 1e-6, RHO0 * 0.99));
  EXPECT_EQ(s.pressure, 0.0);
  EXPECT_EQ(model.strength(s, {}), 0.0);
}

TEST(Jh2Rotation, RigidSpinRotatesAnElasticPreStress) {
  // With d = 0 and a constant spin w_xy = omega, the Jaumann rate s' = w s - s w is solved by
  // s(t) = Q s0 Q^T, Q = [[cos, sin, 0], [-sin, cos, 0], [0, 0, 1]] (omega t): the invariants J2 and J3
  // stay those of s0. The update integrates it with forward Euler, whose per-step error in J2 is
  // O((omega dt)^2), so over a quarter turn in n steps the drift is O(1/n). The pre-stress
  // (von Mises sqrt(2.7) = 1.643 GPa) stays below the strength at mu = 0.01 (6.768 * 0.5748 = 3.89 GPa).
  const Jh2Model model = preset("sic_matrix");
  const SymTensor3 s0{1e9, -0.4e9, -0.6e9, 0.3e9, 0.2e9, -0.1e9};
  const double omega = 1e4, turn = std::acos(0.0);  // a quarter turn, pi/2
  const auto j2 = [](const SymTensor3& s) { return 0.5 * ddot(s, s); };
  const auto j3 = [](const SymTensor3& s) { return determinant(to_mat3(s)); };
  std::vector<double> drift;
  for (int n : {20000, 40000}) {
    PointState s;
    s.deviatoric_stress = s0;
    const PointIncrement inc = increment({}, turn / omega / n, RHO0 * 1.01, Spin{omega, 0, 0});
    for (int i = 0; i < n; ++i) model.update(s, inc);
    EXPECT_EQ(s.effective_plastic_strain, 0.0);
    expect_rel(s.pressure, 2.2361e9);
    EXPECT_NEAR(j2(s.deviatoric_stress), j2(s0), 1e-3 * j2(s0));
    EXPECT_NEAR(j3(s.deviatoric_stress), j3(s0), 2e-3 * std::abs(j3(s0)));
    EXPECT_NEAR(trace(s.deviatoric_stress), 0.0, 1e-6 * std::sqrt(j2(s0)));
    const double c = std::cos(turn), sn = std::sin(turn);
    const SymTensor3 expected = rotate(s0, Mat3{{{{c, sn, 0}, {-sn, c, 0}, {0, 0, 1}}}});
    const SymTensor3 diff = s.deviatoric_stress - expected;
    EXPECT_LT(std::sqrt(ddot(diff, diff)), 2e-3 * std::sqrt(ddot(s0, s0)));
    drift.push_back(std::abs(j2(s.deviatoric_stress) / j2(s0) - 1.0));
  }
  // First order: twice the steps, about half the drift.
  EXPECT_NEAR(drift[0] / drift[1], 2.0, 0.1);
}

// The uniaxial-strain path as the driver applies it: d_xx = -rate, rho = rho0 exp(rate t).
PointState uniaxial_path(const Jh2Model& model, double strain, double rate, int steps) {
  const double dt = std::abs(strain) / rate / steps;
  PointState s;
  for (int n = 1; n <= steps; ++n) {
    model.update(s, increment(SymTensor3{-rate, 0, 0, 0, 0, 0}, dt, RHO0 * std::exp(rate * n * dt)));
  }
  return s;
}

TEST(Jh2Convergence, UniaxialStrainPathConvergesAsStepsGrow) {
  // To -5 % at 1/s the matrix yields (at -1.34 %, see below) and damages; the explicit update is
  // first order in the step, so the error against a fine reference falls as the steps grow.
  const Jh2Model model = preset("sic_matrix");
  const PointState reference = uniaxial_path(model, -0.05, 1.0, 25600);
  ASSERT_GT(reference.damage, 0.01);
  ASSERT_LT(reference.damage, 1.0);
  double previous_stress = 1e300, previous_damage = 1e300;
  for (int steps : {25, 50, 100, 200, 400}) {
    const PointState s = uniaxial_path(model, -0.05, 1.0, steps);
    const double stress_error = std::abs(s.stress().xx - reference.stress().xx);
    const double damage_error = std::abs(s.damage - reference.damage);
    EXPECT_LT(stress_error, previous_stress) << steps << " steps";
    EXPECT_LT(damage_error, previous_damage) << steps << " steps";
    previous_stress = stress_error;
    previous_damage = damage_error;
  }
  EXPECT_LT(previous_stress, 1e-3 * std::abs(reference.stress().xx));
}

// The SPEC's note on Table 1: the model's own HEL in uniaxial strain is not 11.7 GPa. The closed form
// (the root of 2G|e| = sigma_HEL A (P(e)/PHEL + T*)^N along slow uniaxial strain) and the model's
// paths are `scribesph verify` problems (src/verify/jh2_paths.cpp has the derivation): these tests
// check the derivation's numbers against the SPEC and run the same paths.
TEST(Jh2Table1, MatrixFirstYieldsNear6GPaInUniaxialStrain) {
  // The closed form's root, by bisection on [0.001, 0.05], which must bracket it.
  ASSERT_LT(verify::jh2_uniaxial_yield_gap(0.001, G, T_STAR), 0.0);
  ASSERT_GT(verify::jh2_uniaxial_yield_gap(0.05, G, T_STAR), 0.0);
  const verify::UniaxialYield yield = verify::jh2_matrix_uniaxial_yield_closed_form();
  EXPECT_NEAR(yield.strain_magnitude, 0.01335, 0.0001);
  EXPECT_NEAR(yield.stress_xx, -6.05e9, 0.05e9);  // "the matrix first yields at about 6.1 GPa"
  // The model, driven in steps of 1e-5: the last elastic step is within one step of the root and its
  // sigma_xx within 10 MPa (one step is 4.5 MPa).
  scribesph::testing::expect_all_pass(verify::run_problem("jh2_matrix_yield", false));
}

// The fibre's closed-form gap stays negative (strength above the Mises stress) along the whole path,
// and the model agrees: no plastic strain to -30 % compression, s_xx = 4/3 G e.
TEST(Jh2Table1, FibreDoesNotYieldInUniaxialStrain) {
  scribesph::testing::expect_all_pass(verify::run_problem("jh2_fibre_elastic", false));
}

}  // namespace
