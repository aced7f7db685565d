// The homogenised material of a graded block's coarse levels (material/homogenise.hpp): the
// Voigt-Reuss-Hill rule against its bounds and a hand-computed case, the porous solid against
// Eshelby's dilute limit, and the models it builds.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "linear_fluid_model.hpp"
#include "material/homogenise.hpp"
#include "material/jh2.hpp"
#include "material/registry.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::material;

TEST(Homogenise, HillRuleByHand) {
  // K_f = 100, K_m = 300, phi = 1/4: Voigt 250, Reuss 1 / (0.25/100 + 0.75/300) = 200, Hill 225;
  // G_f = 40, G_m = 120: Voigt 100, Reuss 1 / (0.25/40 + 0.75/120) = 80, Hill 90; rho 0.25 2000 + 0.75 3000.
  const ElasticModuli f{100.0, 40.0, 2000.0}, m{300.0, 120.0, 3000.0};
  const ElasticModuli v = voigt_moduli(f, m, 0.25), r = reuss_moduli(f, m, 0.25), h = hill_moduli(f, m, 0.25);
  EXPECT_DOUBLE_EQ(v.bulk, 250.0);
  EXPECT_DOUBLE_EQ(r.bulk, 200.0);
  EXPECT_DOUBLE_EQ(h.bulk, 225.0);
  EXPECT_DOUBLE_EQ(v.shear, 100.0);
  EXPECT_DOUBLE_EQ(r.shear, 80.0);
  EXPECT_DOUBLE_EQ(h.shear, 90.0);
  EXPECT_DOUBLE_EQ(h.density, 2750.0);
  EXPECT_DOUBLE_EQ(r.density, 2750.0);
}

TEST(Homogenise, HillLiesBetweenTheBoundsAndMeetsThePhases) {
  const ElasticModuli f = moduli_of(*make_model("jh2", "sic_fiber", {}, "test"));
  const ElasticModuli m = moduli_of(*make_model("jh2", "sic_matrix", {}, "test"));
  EXPECT_EQ(hill_moduli(f, m, 0.0), m);
  EXPECT_EQ(hill_moduli(f, m, 1.0), f);
  for (const double phi : {0.1, 0.3, 0.611, 0.9}) {
    const ElasticModuli v = voigt_moduli(f, m, phi), r = reuss_moduli(f, m, phi), h = hill_moduli(f, m, phi);
    EXPECT_LT(r.shear, h.shear) << phi;
    EXPECT_LT(h.shear, v.shear) << phi;
    EXPECT_LE(r.bulk, h.bulk * (1 + 1e-15)) << phi;  // the two phases share K1 = 220 GPa
    EXPECT_LE(h.bulk, v.bulk * (1 + 1e-15)) << phi;
    EXPECT_LT(std::min(f.shear, m.shear), r.shear) << phi;
    EXPECT_LT(v.shear, std::max(f.shear, m.shear)) << phi;
  }
}

TEST(Homogenise, PorousSolidByHandAndEshelbyDiluteLimit) {
  // K = G = 3, p = 0.2: K_s = 4, K* = 2.4 / 1.15; G_s = 3 (27 + 24) / 54 = 17/6, G* = 2.4 / (1 + 0.2 * 18/17).
  const ElasticModuli s{3.0, 3.0, 1000.0};
  const ElasticModuli q = with_spherical_pores(s, 0.2);
  EXPECT_NEAR(q.bulk, 2.4 / 1.15, 1e-14);
  EXPECT_NEAR(q.shear, 2.4 / (1.0 + 0.2 * 18.0 / 17.0), 1e-14);
  EXPECT_DOUBLE_EQ(q.density, 800.0);
  EXPECT_EQ(with_spherical_pores(s, 0.0), s);
  // Dilute spherical voids (Eshelby): K/K0 = 1 - p 3(1 - nu)/(2(1 - 2nu)), G/G0 = 1 - p 15(1 - nu)/(7 - 5nu).
  const double nu = 0.25, g = 100e9, k = 2.0 * g * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu));
  const double p = 1e-6;
  const ElasticModuli d = with_spherical_pores({k, g, 3000.0}, p);
  EXPECT_NEAR((1.0 - d.bulk / k) / p, 3.0 * (1.0 - nu) / (2.0 * (1.0 - 2.0 * nu)), 1e-5);
  EXPECT_NEAR((1.0 - d.shear / g) / p, 15.0 * (1.0 - nu) / (7.0 - 5.0 * nu), 1e-5);
}

TEST(Homogenise, Jh2KeepsItsStrengthAndScalesItsEos) {
  const auto matrix = make_model("jh2", "sic_matrix", {}, "test");
  const auto fiber = make_model("jh2", "sic_fiber", {}, "test");
  const ElasticModuli mix = hill_moduli(moduli_of(*fiber), moduli_of(*matrix), 0.611);
  const auto h = homogenised_model(*matrix, mix);
  ASSERT_EQ(h->name(), "jh2");
  EXPECT_EQ(moduli_of(*h), mix);
  EXPECT_DOUBLE_EQ(h->reference_sound_speed(), std::sqrt((mix.bulk + 4.0 / 3.0 * mix.shear) / mix.density));
  const Jh2Parameters& a = static_cast<const Jh2Model&>(*matrix).parameters();
  const Jh2Parameters& b = static_cast<const Jh2Model&>(*h).parameters();
  EXPECT_DOUBLE_EQ(b.K2 / b.K1, a.K2 / a.K1);
  EXPECT_EQ(b.HEL, a.HEL);
  EXPECT_EQ(b.PHEL, a.PHEL);
  EXPECT_EQ(b.T, a.T);
  EXPECT_EQ(b.FS, a.FS);
  EXPECT_EQ(b.D1, a.D1);
}

TEST(Homogenise, ElasticAndAModelWithoutAForm) {
  const auto e = make_model("elastic", "", {{"density", "3000"}, {"youngs_modulus", "400 GPa"}, {"poisson_ratio", "0.25"}},
                            "test");
  const ElasticModuli mix{200e9, 150e9, 2500.0};
  EXPECT_EQ(moduli_of(*homogenised_model(*e, mix)), mix);
  const test_models::LinearFluidModel fluid("linear_fluid", 1000.0, 1e9, false);
  EXPECT_THROW(homogenised_model(fluid, mix), InputError);
}

}  // namespace
