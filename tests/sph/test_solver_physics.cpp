// Physical verification of the SPH solid solver against closed-form answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/symmetric_eigen.hpp"
#include "material/registry.hpp"
#include "solver_fixture.hpp"

namespace {
using namespace scribesph;
using scribesph::testing::block_case;
using scribesph::testing::make_run;
namespace t = scribesph::testing;
constexpr double pi = 3.14159265358979323846;

// The longitudinal (P-wave) speed c_L = sqrt((K + 4G/3)/rho) from an impact front is a problem of
// `scribesph verify` (p_wave, src/verify/solver_problems.cpp); the suite runs it as
// `scribesph verify --quick` (ctest verify.quick), within 3 % as before.

// Objectivity: a pre-stressed block in rigid rotation v = ω × x. The corrected gradient gives L = W
// exactly (d = 0), and the Jaumann rate then only rotates the stress: its invariants stay as they
// were and the components follow σ(t) = R σ0 Rᵀ. A quarter turn at ω dt = 1e-3 (about 1600 steps;
// scribing runs have ω dt below 1e-4). The SPEC's explicit Jaumann update
// s ← s + dt (w s − s w) rotates the in-plane components at 2ω, so s:s grows by at most
// (1 + 4 (ω dt)²) per step: by at most 0.63 % over the turn. Invariants are checked against that
// bound; components against the exact rotation.
// To make L = W exactly at the positions where it is evaluated (after the drift), the velocities
// solve v = W (x + dt v): v = (I − dt W)⁻¹ W x.
TEST(SolverPhysics, RigidRotationKeepsStressInvariants) {
  setup::Case c = block_case(6, 6, 6);
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  const SymTensor3 s0{2e8, -1e8, -1e8, 5e7, -3e7, 4e7};  // deviatoric, Pa
  Vec3 centre;
  for (const Vec3& x : p.position) centre += x;
  centre = centre / static_cast<double>(p.size());
  for (auto& st : p.state) {
    st.deviatoric_stress = s0;
  }
  const double omega = 1e6;  // rad/s about z
  const double dt = 1e-3 / omega;
  const int steps = static_cast<int>(std::lround(0.5 * pi / omega / dt));
  const double a = omega * dt;
  run.solver->initialise();
  for (int s = 0; s < steps; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 r = p.position[i] - centre;
      const Vec3 wr{-omega * r.y, omega * r.x, 0.0};
      p.velocity[i] = Vec3{wr.x - a * wr.y, a * wr.x + wr.y, 0.0} * (1.0 / (1.0 + a * a));
    }
    run.solver->advance_prescribed(dt);
  }
  const double angle = steps * dt * omega;  // the turn actually made, π/2 to within one step
  const Mat3 rot{{{{std::cos(angle), -std::sin(angle), 0}, {std::sin(angle), std::cos(angle), 0}, {0, 0, 1}}}};
  const SymTensor3 expected = rotate(s0, rot);
  const double growth_bound = std::pow(1.0 + 4.0 * a * a, steps);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const material::PointState& st = p.state[i];
    const double j2 = ddot(st.deviatoric_stress, st.deviatoric_stress), j2_0 = ddot(s0, s0);
    ASSERT_GE(j2 / j2_0, 1.0 - 1e-9) << "particle " << i;
    ASSERT_LE(j2 / j2_0, growth_bound) << "particle " << i;
    // The third invariant det(s) grows at most as (s:s)^(3/2); the density (hence the elastic
    // model's pressure K μ) is unchanged, d being zero.
    const double det_ratio = determinant(to_mat3(st.deviatoric_stress)) / determinant(to_mat3(s0));
    ASSERT_GE(det_ratio, 1.0 - 1e-9);
    ASSERT_LE(det_ratio, std::pow(growth_bound, 1.5));
    ASSERT_NEAR(p.density[i] / t::test_density, 1.0, 1e-12);
    const double tol = 0.01 * std::sqrt(j2_0);
    ASSERT_NEAR(st.deviatoric_stress.xx, expected.xx, tol) << i;
    ASSERT_NEAR(st.deviatoric_stress.yy, expected.yy, tol) << i;
    ASSERT_NEAR(st.deviatoric_stress.xy, expected.xy, tol) << i;
    ASSERT_NEAR(st.deviatoric_stress.yz, expected.yz, tol) << i;
    ASSERT_NEAR(st.deviatoric_stress.xz, expected.xz, tol) << i;
  }
}

}  // namespace
