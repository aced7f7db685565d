// Verification problems of the SPH solid solver with closed-form (or independently computed)
// answers: cantilever first bending mode, tensile instability and its remedy, JH-2 uniaxial-strain
// compression against a direct replay of the material model. The cantilever and the JH-2 block are
// problems of `scribesph verify` (src/verify/solver_problems.cpp: their set-up, measures and
// tolerances are there, and this test runs the same functions). docs/verification.md has the studies
// behind each case and the commands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "solver_fixture.hpp"
#include "verify/check_expectations.hpp"
#include "verify/problems.hpp"

namespace {
using namespace scribesph;
using scribesph::testing::block_case;
using scribesph::testing::make_run;
namespace t = scribesph::testing;

// First bending mode of a cantilever (Gray, Monaghan & Swift 2001 style), L/H = 5, against
// Euler-Bernoulli with Timoshenko's shear and rotary inertia to first order (c1 = 1.3219 for the
// clamped-free mode). The SPH period is long and converges to theory (docs/verification.md has the
// study): the free surfaces' one-sided gradients (~3.5/N^2 in period) and the clamp acting ~0.8 dp
// inside its face (~1.7 dp/L). The full variant, N = 16 through the thickness, is 3.3 % above the
// formula and must be within 5 % (~20 s on one core); `scribesph verify --quick` (ctest
// verify.quick) runs the coarse N = 8 variant.
TEST(SolverVerification, CantileverFirstModePeriod) {
  scribesph::testing::expect_all_pass(verify::run_problem("cantilever", /*quick=*/false));
}

// Tensile instability. A 12³ elastic block is first brought, by prescribed motion (exact kinematics),
// to a uniform triaxial stretch of 1 % (σ = 3K·0.01 ≈ 3.9 GPa of hydrostatic tension, uniform to
// round-off). The outer 3 layers are then held fixed at that state, the 6³ interior is released with
// tiny random velocities (1 mm/s), and the momentum equation runs 400 steps (about 2 sound crossings
// of the interior) without artificial viscosity. The state is an equilibrium, but in tension
// SPH's pair forces make it unstable: without a remedy (ε = 0) the perturbation grows by orders of
// magnitude and particles clump (the closest pair comes within about half a spacing); with the
// Gray-Monaghan artificial stress (ε = 0.3, the default) the lattice stays uniform (closest pair
// within 1 % of the spacing). The remedy slows the growth rather than removing it entirely: run on
// past 500 steps, the remedied block also develops ~10 % spacing disturbances (docs/verification.md). The clumping measure is the smallest distance between an interior
// particle and any neighbour, relative to the stretched spacing, taken over the whole run.
double tension_min_spacing(double artificial_stress) {
  const int n = 12, shell = 3, steps = 400;
  const double dp = 1e-6, strain = 0.01;
  setup::Case c = block_case(n, n, n, dp);
  c.solver.artificial_stress = artificial_stress;
  // The 400 steps are at CFL 0.3 (about two sound crossings): the measure is over a simulated time,
  // and at the default step they would cover twice as long, past where the remedy holds.
  c.solver.cfl = 0.3;
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  Vec3 centre;
  for (const Vec3& x : p.position) centre += x;
  centre = centre * (1.0 / static_cast<double>(p.size()));
  // Uniform expansion v = ε̇ (x − x_c) evaluated at the drifted positions: v = ε̇/(1 − ε̇ dt) (x − x_c).
  const int ramp = 100;
  const double dt = 4e-11, rate = strain / (ramp * dt);
  run.solver->initialise();
  for (int s = 0; s < ramp; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = (p.position[i] - centre) * (rate / (1.0 - rate * dt));
    run.solver->advance_prescribed(dt);
  }
  const double a = dp * std::exp(strain);  // the stretched spacing
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::size_t interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 q = (p.position[i] - centre) * (1.0 / a);  // lattice coordinates about the centre
    const double lim = 0.5 * (n - 1) - shell + 0.5;
    const bool inner = std::fabs(q.x) < lim && std::fabs(q.y) < lim && std::fabs(q.z) < lim;
    if (inner) {
      p.velocity[i] = Vec3{normal(rng), normal(rng), normal(rng)} * 1e-3;
      ++interior;
    } else {
      p.flags[i] |= sph::flag_fixed;
      p.velocity[i] = Vec3{};
    }
  }
  EXPECT_EQ(interior, 216u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i)) continue;
    EXPECT_NEAR(p.state[i].pressure, -3.0 * t::test_bulk * strain, 0.02 * 3.0 * t::test_bulk * strain);
  }
  run.solver->initialise();
  double min_ratio = 1e30;
  for (int s = 1; s <= steps; ++s) {
    run.solver->step();
    if (s % 20 != 0) continue;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.is_fixed(i)) continue;
      for (const std::uint32_t j : run.solver->neighbours().of(i))
        min_ratio = std::min(min_ratio, norm(p.position[i] - p.position[j]) / a);
    }
  }
  return min_ratio;
}

TEST(SolverVerification, TensionStaysUniformOnlyWithArtificialStress) {
  const double with_remedy = tension_min_spacing(0.3);
  const double without = tension_min_spacing(0.0);
  std::cout << "tension: closest pair / spacing with artificial stress " << with_remedy << ", without " << without << "\n";
  EXPECT_GT(with_remedy, 0.99) << "closest pair with artificial stress: " << with_remedy << " spacings";
  EXPECT_LT(without, 0.7) << "closest pair without artificial stress: " << without << " spacings";
}

// JH-2 uniaxial-strain compression of an 8^3 SiC-matrix block by prescribed motion to 3 % in 300
// steps: every particle follows a direct replay of the material model (interior within 2 %, every
// particle within 1e-9 of the stress scale), through yield and damage.
TEST(SolverVerification, Jh2UniaxialStrainMatchesMaterialReplay) {
  scribesph::testing::expect_all_pass(verify::run_problem("jh2_block", /*quick=*/false));
}

}  // namespace
