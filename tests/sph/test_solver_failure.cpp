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
// with the artificial viscosity on, for 100 ns, each particle carrying the bulking pressure
// `bulking`. Failed material carries no tension: it expands while it has a pressure (the bulking
// pressure pushes it apart until P = K1 mu + K2 mu^2 + bulking = 0, at mu0 < 0) and then separates,
// its density held. So no density falls much below rho0 (1 + mu0), and K + I is conserved (the
// bulking pressure's work turns internal energy into kinetic; the viscosity turns kinetic into
// internal). Without the hold the separating particles' densities fall (to 17 kg/m^3 here), their
// volumes m/rho grow, the viscous terms (~ 1/rho) grow with them and the kinetic energy grows by a
// quarter; with the density held at rho0 instead, a bulking pressure pushes for ever at rho0 and
// K + I grows without bound.
struct Separation {
  double min_density, mu0;
  sph::EnergyMomentum start, end;
};

Separation separate(double bulking) {
  const double dp = 1e-6;
  const int n = 8;
  setup::Case c = failed_jh2_block(n, dp);
  c.solver.viscosity_alpha = 1.0;
  c.solver.viscosity_beta = 2.0;
  c.solver.cfl = 0.3;  // the density bounds below allow one step's expansion at this step size
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  fail_everything(p);
  for (auto& s : p.state) s.bulking_pressure = bulking;
  scribesph::testing::randomise_velocities(p, 7, 30.0);
  const Vec3 centre{0.5 * n * dp, 0.0, -0.5 * n * dp};
  const double rate = 2e7;  // 1/s: the block doubles its size in 50 ns
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] += (p.position[i] - centre) * rate;
  run.solver->initialise();
  Separation r{rho0, (-k1 + std::sqrt(k1 * k1 - 4.0 * k2 * bulking)) / (2.0 * k2), run.solver->energy_momentum(), {}};
  while (run.solver->time() < 100e-9) {
    run.solver->step();
    const auto bad = run.solver->check_health();
    EXPECT_FALSE(bad.has_value()) << bad->quantity << " at step " << run.solver->steps();
    if (bad) break;
    for (double rho : p.density) r.min_density = std::min(r.min_density, rho);
  }
  r.end = run.solver->energy_momentum();
  return r;
}

TEST(SolverFailure, FluidFailedMaterialSeparatesWithoutStretching) {
  const Separation r = separate(0.0);
  EXPECT_EQ(r.mu0, 0.0);
  // Held at P = 0: below rho0 only by the last step of a particle that was compressed by a
  // neighbour and expanded past rho0 in that step (3 rate dt = 2e-3 at most).
  EXPECT_GE(r.min_density, rho0 * (1.0 - 2e-3));
  EXPECT_LE(r.end.total_kinetic(), r.start.total_kinetic() * (1.0 + 1e-9));  // only the viscosity does work
  EXPECT_NEAR((r.end.total_kinetic() + r.end.total_internal()) / (r.start.total_kinetic() + r.start.total_internal()), 1.0, 0.01);
  EXPECT_NEAR(norm(r.end.momentum - r.start.momentum) / norm(r.start.momentum), 0.0, 1e-9);
}

TEST(SolverFailure, FluidBulkingPressureExpandsFailedMaterialThenStops) {
  const Separation r = separate(1e9);  // mu0 = -0.46 %
  EXPECT_LT(r.min_density, rho0 * (1.0 + 0.5 * r.mu0));  // it did expand under its bulking pressure
  EXPECT_GE(r.min_density, rho0 * (1.0 + 2.0 * r.mu0));  // and stopped at about mu0 (a step over)
  EXPECT_GT(r.end.total_kinetic(), r.start.total_kinetic());  // the bulking pressure's work
  EXPECT_NEAR((r.end.total_kinetic() + r.end.total_internal()) / (r.start.total_kinetic() + r.start.total_internal()), 1.0, 0.01);
  EXPECT_NEAR(norm(r.end.momentum - r.start.momentum) / norm(r.start.momentum), 0.0, 1e-9);
}

// Uniform compression then the same expansion, prescribed: v = -rate (x - centre), then +rate. Under
// compression a failed particle carries the EOS pressure P = K1 mu + K2 mu^2 (K3 = 0, no bulking:
// it failed before it was damaged) with mu = rho/rho0 - 1, and no deviatoric stress; pulled back
// past its reference density it carries nothing and keeps its density. The interior particle's density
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
  // Back at rho0 (within the step in which the pressure reached zero), no pressure, and held there.
  const double held = p.density[middle];
  EXPECT_NEAR(held / rho0, 1.0, 3.0 * rate * dt);
  EXPECT_EQ(p.state[middle].pressure, 0.0);
  for (int s = 0; s < 100; ++s) {
    run.solver->advance_prescribed(dt);
    set_velocity(-rate);
  }
  EXPECT_EQ(p.density[middle], held);
  EXPECT_EQ(p.state[middle].pressure, 0.0);
}

}  // namespace
