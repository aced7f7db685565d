// The functions the CPU solver and the GPU backend share (SCRIBESPH_HD headers) against their
// closed forms, where they are new with the backend: the pair terms, the lanes' order, the CFL step
// of one particle and of the model, the surfaces' inside distances and the material dispatch. (The
// kernel, the JH-2 steps, the penalty law and the gradient correction keep their own tests in
// tests/sph, tests/material and tests/contact, now through the shared functions.)
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/surface_functions.hpp"
#include "gpu/device_solver.hpp"
#include "material/elastic.hpp"
#include "material/jh2.hpp"
#include "sph/kernel_functions.hpp"
#include "sph/pair_terms.hpp"
#include "sph/time_step.hpp"

namespace scribesph {
namespace {

sph::PairData pair_data(bool wendland, double h, double spacing) {
  const sph::KernelShape k = sph::make_kernel_shape(wendland, h);
  sph::PairData d;
  d.wendland = wendland;
  d.h = h;
  d.inv_h = 1.0 / h;
  d.support2 = 4.0 * h * h;
  d.kernel_norm = sph::kernel_value(k, 0.0);
  d.inv_w_spacing = 1.0 / sph::kernel_value(k, spacing);
  d.eta2 = 0.01 * h * h;
  d.alpha = 1.0;
  d.beta = 2.0;
  return d;
}

TEST(SharedPairTerms, GradientShapeIsTheKernelsGradientFactorOverItsValueAtZero) {
  for (const bool wendland : {true, false}) {
    const double h = 1.3e-6;
    const sph::KernelShape k = sph::make_kernel_shape(wendland, h);
    const sph::PairData d = pair_data(wendland, h, 1e-6);
    for (const double q : {0.05, 0.5, 0.99, 1.01, 1.5, 1.95}) {
      const double r = q * h;
      EXPECT_NEAR(sph::pair_gradient_shape(d, r * r, d.inv_h), sph::kernel_gradient_factor(k, r) / sph::kernel_gradient_factor(k, 0.0),
                  1e-14)
          << (wendland ? "wendland" : "cubic") << " q = " << q;
    }
  }
  // Wendland C2 in closed form: (1 − q/2)³.
  const sph::PairData d = pair_data(true, 1.0, 1.0);
  EXPECT_NEAR(sph::pair_gradient_shape(d, 0.64, d.inv_h), std::pow(1.0 - 0.4, 3), 1e-15);
}

TEST(SharedPairTerms, ArtificialStressFactorIsTheFourthPowerOfWOverWAtTheSpacing) {
  for (const bool wendland : {true, false}) {
    const double h = 1.3e-6, spacing = 1e-6;
    const sph::KernelShape k = sph::make_kernel_shape(wendland, h);
    const sph::PairData d = pair_data(wendland, h, spacing);
    EXPECT_NEAR(sph::pair_artificial_stress_factor(d, spacing * spacing, d.inv_h), 1.0, 1e-14);
    for (const double r : {0.3e-6, 1.4e-6, 2.2e-6}) {
      EXPECT_NEAR(sph::pair_artificial_stress_factor(d, r * r, d.inv_h),
                  std::pow(sph::kernel_value(k, r) / sph::kernel_value(k, spacing), 4), 1e-13);
    }
  }
}

TEST(SharedPairTerms, ViscosityIsMonaghansPiWithTheMeanSoundSpeedAndDensity) {
  const double h = 1.3e-6;
  const sph::PairData d = pair_data(true, h, 1e-6);
  const double r2 = 1.1e-12, vr = -3.0e-6 * 20.0;  // approaching: v·r < 0
  const double rho_i = 3163.0, rho_j = 2370.0, c_i = 11000.0, c_j = 9000.0;
  const double mu = h * vr / (r2 + 0.01 * h * h);
  const double pi = (-1.0 * 0.5 * (c_i + c_j) * mu + 2.0 * mu * mu) / (0.5 * (rho_i + rho_j));
  EXPECT_NEAR(sph::pair_minus_viscosity(d, r2, vr, rho_i, rho_j, c_i, c_j, d.h, d.eta2) / -pi, 1.0, 1e-14);
}

TEST(SharedPairTerms, LanesAreAddedAsATreeNotFromLeftToRight) {
  // ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7)): 1e17 swallows each 1 before it cancels, so
  // the tree gives 0 where a left-to-right sum gives 1.
  const double v[8] = {1e17, 1.0, -1e17, 1.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(sph::sum_of_lanes(v), 0.0);
  double serial = 0.0;
  for (const double x : v) serial += x;
  EXPECT_EQ(serial, 1.0);
}

TEST(SharedPairTerms, ParticleTimeStepIsHOverSoundPlusSpeed) {
  EXPECT_DOUBLE_EQ(sph::particle_time_step(1.3e-6, 12000.0, 1000.0), 1.3e-6 / 13000.0);
  EXPECT_TRUE(std::isinf(sph::particle_time_step(1.3e-6, 0.0, 0.0)));
}

TEST(SharedPairTerms, StableTimeStepIsCflTimesTheSmallestUnlessTheCapIsSmaller) {
  EXPECT_EQ(sph::stable_time_step(0.55, 1e-10, INFINITY), 0.55 * 1e-10);
  EXPECT_EQ(sph::stable_time_step(0.55, 1e-10, 2e-11), 2e-11);
  EXPECT_EQ(sph::stable_time_step(0.55, 1e-10, 0.55 * 1e-10), 0.55 * 1e-10);
  EXPECT_TRUE(std::isinf(sph::stable_time_step(0.55, INFINITY, INFINITY)));  // no particle left
}

TEST(SharedSurfaces, InsideDistancesOfCubeSphereAndCone) {
  // The unit cube [0, 1]³ as six planes: at (0.2, 0.5, 0.7) the nearest face is x = 0, 0.2 away.
  const contact::SurfacePlane cube[6] = {{{-1, 0, 0}, 0.0}, {{1, 0, 0}, 1.0}, {{0, -1, 0}, 0.0},
                                         {{0, 1, 0}, 1.0},  {{0, 0, -1}, 0.0}, {{0, 0, 1}, 1.0}};
  int face = -1;
  EXPECT_DOUBLE_EQ(contact::convex_plane_distance(cube, 6, {0.2, 0.5, 0.7}, face), -0.2);
  EXPECT_EQ(face, 0);
  EXPECT_DOUBLE_EQ(contact::convex_plane_distance(cube, 6, {1.5, 0.5, 0.5}, face), 0.5);
  Vec3 n;
  EXPECT_DOUBLE_EQ(contact::sphere_distance({1, 2, 3}, 2.0, {1, 2, 4.5}, n), -0.5);
  EXPECT_EQ(n, (Vec3{0, 0, 1}));
  // A 45° cone of height 1: at (0.1, 0, 0.5) the side line is (0.5 − 0.1) sin 45° away, nearer
  // than the top (0.5).
  const double s = std::sin(std::numbers::pi / 4), c = std::cos(std::numbers::pi / 4);
  double d = 0.0;
  ASSERT_TRUE(contact::cone_inside_distance(c, s, 1.0, {0.1, 0.0, 0.5}, d, n));
  EXPECT_NEAR(d, -(0.5 - 0.1) * s, 1e-15);
  EXPECT_NEAR(n.x, c, 1e-15);
  EXPECT_NEAR(n.z, -s, 1e-15);
  EXPECT_FALSE(contact::cone_inside_distance(c, s, 1.0, {0.9, 0.0, 0.5}, d, n));
}

TEST(SharedMaterials, ElasticUpdateInUniaxialStrainAndTheDispatchPickTheModel) {
  material::ElasticParameters p{3000.0, 160e9, 80e9};
  const material::ElasticModel model(p);
  material::PointState s;
  material::PointIncrement inc;
  inc.rate_of_deformation = {1e3, 0, 0, 0, 0, 0};
  inc.dt = 1e-6;
  inc.density = 3000.0 * std::exp(-1e-3);
  const gpu::MaterialConstants m = *gpu::material_constants<material::Models>(model, 0.0);
  const material::PointUpdate up = gpu::material_point_update(m, s, inc);
  // s_xx = 2G (2/3) d dt, P = K (ρ/ρ0 − 1).
  EXPECT_NEAR(s.deviatoric_stress.xx, 2.0 * 80e9 * (2.0 / 3.0) * 1e-3, 1e-3);
  EXPECT_NEAR(s.pressure, 160e9 * (std::exp(-1e-3) - 1.0), 1e-3);
  EXPECT_DOUBLE_EQ(up.sound_speed, std::sqrt((160e9 + 4.0 / 3.0 * 80e9) / 3000.0));

  // JH-2 through the dispatch is Jh2Model::update, bit for bit, in a step that yields.
  material::Jh2Parameters j;
  j.A = 0.96; j.B = 0.35; j.C = 0.09; j.M = 1.0; j.N = 0.65; j.EPSI = 1.0; j.SFMAX = 0.132; j.BETA = 1.0;
  j.D1 = 0.48; j.D2 = 0.48; j.HEL = 11.7e9; j.PHEL = 7e9; j.K1 = 220e9; j.K2 = 361e9; j.K3 = 0.0; j.FS = 0.2;
  j.density = 3163.0; j.G = 170e9; j.T = 0.75e9;
  const material::Jh2Model jh2(j);
  material::PointState a, b;
  a.deviatoric_stress = b.deviatoric_stress = {-12e9, 6e9, 6e9, 3e9, 0, 0};  // Mises 18.7 GPa > 11.5 GPa
  a.pressure = b.pressure = 5e9;
  material::PointIncrement shear;
  shear.rate_of_deformation = {-1e5, 0.5e5, 0.5e5, 2e4, 0, 0};
  shear.dt = 1e-9;
  shear.density = 3163.0 * 1.02;
  const gpu::MaterialConstants mj = *gpu::material_constants<material::Models>(jh2, 0.0);
  EXPECT_NE(mj.point.index, m.point.index);
  const material::PointUpdate ua = jh2.update(a, shear), ub = gpu::material_point_update(mj, b, shear);
  EXPECT_GT(ua.plastic_strain_increment, 0.0);
  EXPECT_EQ(a.deviatoric_stress, b.deviatoric_stress);
  EXPECT_EQ(a.damage, b.damage);
  EXPECT_EQ(ua.strength, ub.strength);
}

}  // namespace
}  // namespace scribesph
