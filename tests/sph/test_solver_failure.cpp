// Failed material in the solver: `failure = "fluid"` keeps failed particles in the interactions with
// a pressure in compression only (no deviatoric stress, no tension); `erode` takes them out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solver_fixture.hpp"

namespace {
using namespace scribesph;
using scribesph::testing::block_case;
using scribesph::testing::make_run;

// The SiC matrix of the paper's Table 1 (material/jh2.cpp cites it): rho0 and the EOS.
constexpr double rho0 = 3163.0;
constexpr double k1 = 220e9, k2 = 361e9;

setup::Case failed_jh2_block(int n, double spacing) {
  setup::Case c = block_case(n, n, n, spacing);
  c.materials = {{"solid", "jh2", "sic_matrix", {}}};
  c.solver.failure = setup::FailureMode::fluid;
  return c;
}

void fail_everything(sph::Particles& p) {
  for (auto& s : p.state) s.failed = true;
}

// A failed block flying apart, v = rate (x - centre) plus a random part that makes neighbours meet,
// with the artificial viscosity on. Failed material carries no tension, so nothing stretches it: it
// separates, every density stays at rho0 (or above, where particles meet), and the only forces are
// the viscosity's and the compressive pressure's, so K + I is conserved and the kinetic energy cannot
// grow. Without the floor on the density of failed particles the separating particles' densities
// fall, their volumes m/rho grow, the viscous terms (~ 1/rho) grow with them and the block blows up
// within a few hundred steps.
TEST(SolverFailure, FluidFailedMaterialSeparatesWithoutStretching) {
  const double dp = 1e-6;
  const int n = 8;
  setup::Case c = failed_jh2_block(n, dp);
  c.solver.viscosity_alpha = 1.0;
  c.solver.viscosity_beta = 2.0;
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  fail_everything(p);
  scribesph::testing::randomise_velocities(p, 7, 30.0);
  const Vec3 centre{0.5 * n * dp, 0.0, -0.5 * n * dp};
  const double rate = 2e7;  // 1/s: the block doubles its size in 50 ns
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] += (p.position[i] - centre) * rate;
  run.solver->initialise();
  const sph::EnergyMomentum start = run.solver->energy_momentum();
  double min_density = rho0;
  while (run.solver->time() < 100e-9) {
    run.solver->step();
    ASSERT_FALSE(run.solver->check_health().has_value())
        << run.solver->check_health()->quantity << " at step " << run.solver->steps();
    for (double rho : p.density) min_density = std::min(min_density, rho);
  }
  const sph::EnergyMomentum end = run.solver->energy_momentum();
  EXPECT_GE(min_density, rho0);
  EXPECT_LE(end.kinetic, start.kinetic * (1.0 + 1e-9));
  EXPECT_NEAR((end.kinetic + end.internal) / (start.kinetic + start.internal), 1.0, 0.01);
  EXPECT_NEAR(norm(end.momentum - start.momentum) / norm(start.momentum), 0.0, 1e-9);
}

// Uniform compression then the same expansion, prescribed: v = -rate (x - centre), then +rate. Under
// compression a failed particle carries the EOS pressure P = K1 mu + K2 mu^2 (K3 = 0, no bulking:
// it failed before it was damaged) with mu = rho/rho0 - 1, and no deviatoric stress; pulled back
// past its reference density it carries nothing and keeps rho0. The interior particle's density
// follows the exact continuity solution rho0 (1 + volumetric strain)^-1 of the linear field.
TEST(SolverFailure, FluidFailedMaterialCarriesPressureInCompressionOnly) {
  const double dp = 1e-6;
  const int n = 9;
  auto run = make_run(failed_jh2_block(n, dp));
  sph::Particles& p = run.workpiece.particles;
  fail_everything(p);
  const Vec3 centre{0.5 * n * dp, 0.5 * dp, -0.5 * n * dp};
  const std::size_t middle = sph::nearest_particle(p, centre);
  const double rate = 1e6, dt = 1e-11;
  const auto set_velocity = [&](double r) {
    for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = (p.position[i] - centre) * (-r);
  };
  set_velocity(rate);
  run.solver->initialise();
  const double steps = 2000;  // each linear dimension shrinks by 2 %: mu = 0.0625
  for (int s = 0; s < steps; ++s) {
    run.solver->advance_prescribed(dt);
    set_velocity(rate);  // keep the field linear in the current positions
  }
  // With v = -rate (x - c) re-imposed each step, lengths scale by (1 - rate dt) per step.
  const double stretch = std::pow(1.0 - rate * dt, steps);
  const double rho = rho0 / (stretch * stretch * stretch);
  const double mu = rho / rho0 - 1.0;
  EXPECT_NEAR(p.density[middle] / rho, 1.0, 1e-3);
  const material::PointState& st = p.state[middle];
  const double mu_particle = p.density[middle] / rho0 - 1.0;
  EXPECT_NEAR(st.pressure / (k1 * mu_particle + k2 * mu_particle * mu_particle), 1.0, 1e-9);
  EXPECT_GT(st.pressure, 0.9 * (k1 * mu + k2 * mu * mu));
  EXPECT_EQ(ddot(st.deviatoric_stress, st.deviatoric_stress), 0.0);

  set_velocity(-rate);
  for (int s = 0; s < 2 * steps; ++s) {
    run.solver->advance_prescribed(dt);
    set_velocity(-rate);
  }
  EXPECT_EQ(p.density[middle], rho0);
  EXPECT_EQ(p.state[middle].pressure, 0.0);
}

}  // namespace
