// The hypoelastic model against Hooke's law and a rigid rotation, and its parameter pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "material/elastic.hpp"
#include "material/registry.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::material;

// E = 400 GPa, nu = 0.25: G = E / 2(1 + nu) = 160 GPa, K = E / 3(1 - 2 nu) = 266.667 GPa,
// lambda = E nu / ((1 + nu)(1 - 2 nu)) = 100 / 0.625 = 160 GPa.
constexpr double E = 400e9, NU = 0.25, G = 160e9, K = 400e9 / 1.5, LAMBDA = 160e9, RHO0 = 3000.0;

std::unique_ptr<Model> young_model() {
  return make_model("elastic", "",
                    {{"density", "3000"}, {"youngs_modulus", "400 GPa"}, {"poisson_ratio", "0.25"}}, "test");
}

TEST(Elastic, ModuliFromEitherPair) {
  const auto a = young_model();
  EXPECT_NEAR(a->shear_modulus(), G, 1e-3);
  EXPECT_NEAR(a->bulk_modulus(), K, 1e-3);
  const auto b = make_model(
      "elastic", "",
      {{"density", "3 g/cm^3"}, {"bulk_modulus", "266.66666666666667 GPa"}, {"shear_modulus", "160 GPa"}},
      "test");
  EXPECT_NEAR(b->shear_modulus(), G, 1e-3);
  EXPECT_NEAR(b->bulk_modulus(), K, 1e-3);
  EXPECT_DOUBLE_EQ(b->reference_density(), RHO0);
  // c = sqrt((K + 4G/3) / rho0) = sqrt((266.667 + 213.333) GPa / 3000) = sqrt(1.6e8) = 12649.1 m/s.
  EXPECT_NEAR(a->reference_sound_speed(), std::sqrt(1.6e8), 1e-6);
}

TEST(Elastic, RangeIsHalfTheYoungsModulus) {
  // E = 9 K G / (3 K + G) = 9 (266.667)(160) / (800 + 160) GPa = 400 GPa; the range is E / 2.
  EXPECT_NEAR(young_model()->stress_limit(), 0.5 * E, 1e-3);
  // A model that yields bounds its own stress: no range of its own.
  const auto jh2 = make_model("jh2", "sic_matrix", {}, "test");
  EXPECT_EQ(jh2->stress_limit(), std::numeric_limits<double>::infinity());
}

TEST(Elastic, OneStepIsHookesLaw) {
  // Small strain eps = d dt; with rho = rho0 (1 - tr eps), mu = -tr eps and P = K mu = -K tr eps,
  // so sigma = 2G dev(eps) - P I = 2G eps + (K - 2G/3) tr(eps) I = lambda tr(eps) I + 2G eps, Hooke's
  // law with lambda = K - 2G/3 = 266.667 - 106.667 = 160 GPa.
  const auto model = young_model();
  const SymTensor3 d{-2.0, 0.5, 1.0, 0.3, -0.7, 0.2};
  const double dt = 1e-4;
  const SymTensor3 eps = d * dt;
  PointIncrement inc;
  inc.rate_of_deformation = d;
  inc.dt = dt;
  inc.density = RHO0 * (1.0 - trace(eps));
  PointState s;
  const PointUpdate u = model->update(s, inc);
  const SymTensor3 hooke = LAMBDA * trace(eps) * SymTensor3::identity() + 2.0 * G * eps;
  const SymTensor3 sigma = s.stress();
  for (const auto& [got, want] :
       {std::pair{sigma.xx, hooke.xx}, std::pair{sigma.yy, hooke.yy}, std::pair{sigma.zz, hooke.zz},
        std::pair{sigma.xy, hooke.xy}, std::pair{sigma.yz, hooke.yz}, std::pair{sigma.xz, hooke.xz}}) {
    EXPECT_NEAR(got, want, 1e-9 * std::abs(E * 2e-4));
  }
  // Hand check of one component: tr eps = (-2 + 0.5 + 1) 1e-4 = -0.5e-4, eps_xx = -2e-4:
  // sigma_xx = lambda tr eps + 2G eps_xx = 160e9 * -0.5e-4 + 320e9 * -2e-4 = -8e6 - 64e6 = -72 MPa.
  EXPECT_NEAR(sigma.xx, -72e6, 1e-3);
  EXPECT_EQ(u.strength, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(s.failed);
}

TEST(Elastic, RigidRotationKeepsTheInvariants) {
  // d = 0, spin about z: s(t) = Q s0 Q^T (see test_jh2_update.cpp); forward Euler keeps J2, J3 to
  // O(omega dt) over the turn. Pressure stays K mu.
  const auto model = young_model();
  const SymTensor3 s0{2e8, -1e8, -1e8, 5e7, -3e7, 4e7};
  const double omega = 2e3, angle = 1.0;  // one radian
  const int n = 20000;
  PointState s;
  s.deviatoric_stress = s0;
  PointIncrement inc;
  inc.spin = Spin{omega, 0, 0};
  inc.dt = angle / omega / n;
  inc.density = RHO0 * 1.001;
  for (int i = 0; i < n; ++i) model->update(s, inc);
  EXPECT_NEAR(0.5 * ddot(s.deviatoric_stress, s.deviatoric_stress), 0.5 * ddot(s0, s0),
              1e-3 * 0.5 * ddot(s0, s0));
  const double j3 = determinant(to_mat3(s0));
  EXPECT_NEAR(determinant(to_mat3(s.deviatoric_stress)), j3, 1.5e-3 * std::abs(j3));
  const Mat3 q{{{{std::cos(angle), std::sin(angle), 0}, {-std::sin(angle), std::cos(angle), 0}, {0, 0, 1}}}};
  const SymTensor3 diff = s.deviatoric_stress - rotate(s0, q);
  EXPECT_LT(std::sqrt(ddot(diff, diff)), 1e-3 * std::sqrt(ddot(s0, s0)));
  EXPECT_NEAR(s.pressure, K * 0.001, 1e-6 * K * 0.001);
}

std::string error_of(const std::vector<Override>& o) {
  try {
    make_model("elastic", "", o, "case.toml: materials.holder");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Elastic, ExactlyOnePairIsRequired) {
  EXPECT_NE(error_of({{"density", "3000"},
                      {"youngs_modulus", "400 GPa"},
                      {"poisson_ratio", "0.25"},
                      {"shear_modulus", "160 GPa"}})
                .find("not both"),
            std::string::npos);
  EXPECT_NE(error_of({{"density", "3000"}}).find("youngs_modulus"), std::string::npos);
  EXPECT_NE(error_of({{"density", "3000"}, {"youngs_modulus", "400 GPa"}}).find("poisson_ratio: missing"),
            std::string::npos);
  EXPECT_NE(error_of({{"density", "3000"}, {"bulk_modulus", "200 GPa"}}).find("shear_modulus: missing"),
            std::string::npos);
  EXPECT_NE(error_of({{"youngs_modulus", "400 GPa"}, {"poisson_ratio", "0.25"}}).find("density"),
            std::string::npos);
  // Messages start with where the values came from.
  EXPECT_EQ(error_of({{"density", "3000"}}).rfind("case.toml: materials.holder: ", 0), 0u);
}

TEST(Elastic, OutOfRangeValuesRejected) {
  EXPECT_NE(error_of({{"density", "0"}, {"youngs_modulus", "400 GPa"}, {"poisson_ratio", "0.25"}})
                .find("density: must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of({{"density", "3000"}, {"youngs_modulus", "-1"}, {"poisson_ratio", "0.25"}})
                .find("youngs_modulus: must be > 0"),
            std::string::npos);
  for (const char* nu : {"0.5", "-1", "0.7"}) {
    EXPECT_NE(error_of({{"density", "3000"}, {"youngs_modulus", "400 GPa"}, {"poisson_ratio", nu}})
                  .find("poisson_ratio: must lie in (-1, 0.5)"),
              std::string::npos)
        << nu;
  }
  EXPECT_NE(error_of({{"density", "3000"}, {"bulk_modulus", "0"}, {"shear_modulus", "1 GPa"}})
                .find("bulk_modulus: must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of({{"density", "3000"}, {"bulk_modulus", "1 GPa"}, {"shear_modulus", "0"}})
                .find("shear_modulus: must be > 0"),
            std::string::npos);
}

}  // namespace
