// Conservation and consistency of the SPH discretisation:
//  - patch test: a linear velocity field gives the exact velocity gradient at every particle,
//    surface and corner particles included;
//  - linear momentum of a free body with internal stresses is conserved to round-off;
//  - the total energy (kinetic + stored elastic) of a free elastic vibration without artificial
//    viscosity drifts by less than 1 % over several periods;
//  - results are bit-for-bit identical for 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "solver_fixture.hpp"
#include "sph/velocity_gradient.hpp"

namespace {
using namespace scribesph;
using scribesph::testing::block_case;
using scribesph::testing::make_run;

TEST(SolverPatch, LinearVelocityGivesExactGradientEverywhere) {
  setup::Case c = block_case(7, 6, 5);
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  // v = A x + b with a full (non-symmetric) A.
  const Mat3 a{{{{0.3, -1.2, 0.7}, {2.1, -0.4, 0.9}, {-0.8, 1.5, 0.25}}}};
  const Vec3 b{4.0, -2.0, 1.0};
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = a * (p.position[i] * 1e6) + b;
  run.solver->initialise();  // builds the neighbour lists
  std::vector<double> volume(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) volume[i] = p.mass[i] / p.density[i];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Mat3 l = sph::velocity_gradient(p, run.solver->neighbours().of(i), volume, run.solver->kernel(), i);
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s)
        ASSERT_NEAR(l(r, s) * 1e-6, a(r, s), 1e-10) << "particle " << i << " component " << r << s;
  }
}

// A free block given a random velocity field: stresses develop everywhere; the sum of m v must not
// change beyond round-off (pair forces are exact negatives of each other).
TEST(SolverConservation, LinearMomentumToRoundOff) {
  setup::Case c = block_case(8, 7, 6);
  scribesph::testing::with_viscosity_and_artificial_stress(c);  // both are pairwise symmetric
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  scribesph::testing::randomise_velocities(p, 7, 5.0);
  run.solver->initialise();
  const Vec3 m0 = run.solver->energy_momentum().momentum;
  double scale = 0.0;  // Σ m |v|: the size of the momentum round-off is relative to this
  for (std::size_t i = 0; i < p.size(); ++i) scale += p.mass[i] * norm(p.velocity[i]);
  for (int s = 0; s < 200; ++s) run.solver->step();
  const Vec3 m1 = run.solver->energy_momentum().momentum;
  double max_stress = 0.0;
  for (const auto& st : p.state) max_stress = std::max(max_stress, von_mises(st.stress()));
  EXPECT_GT(max_stress, 1e6);  // the body really carries internal stresses
  EXPECT_LT(norm(m1 - m0), 1e-13 * scale) << "momentum drift " << norm(m1 - m0) << " of " << scale;
}

// Free-free longitudinal vibration of a bar, v_x = v0 cos(π x/L): without artificial viscosity the
// sum of kinetic and stored elastic energy, Σ ½ m v² + Σ V (s:s/(4G) + P²/(2K)), is a constant of
// the continuous problem; the scheme must keep it within 1 % over three periods T = 2L/c_bar.
TEST(SolverConservation, ElasticVibrationEnergy) {
  const int nx = 24;
  setup::Case c = block_case(nx, 4, 4);
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  const double length = nx * c.workpiece.spacing;
  constexpr double pi = 3.14159265358979323846;
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = {1.0 * std::cos(pi * p.position[i].x / length), 0, 0};
  run.solver->initialise();
  const double e0 = run.solver->energy_momentum().total_kinetic() + run.solver->elastic_energy();
  const double c_bar = std::sqrt(scribesph::testing::test_youngs / scribesph::testing::test_density);
  const double period = 2.0 * length / c_bar;
  double max_dev = 0.0, min_kinetic = e0;
  while (run.solver->time() < 3.0 * period) {
    run.solver->step();
    const double ke = run.solver->energy_momentum().total_kinetic();
    const double e = ke + run.solver->elastic_energy();
    max_dev = std::max(max_dev, std::fabs(e - e0) / e0);
    min_kinetic = std::min(min_kinetic, ke);
  }
  EXPECT_LT(min_kinetic, 0.2 * e0);  // energy really went back and forth between the two forms
  EXPECT_LT(max_dev, 0.01);
}

std::vector<Vec3> run_with_threads(int threads) {
  omp_set_num_threads(threads);
  setup::Case c = block_case(10, 9, 8);
  scribesph::testing::with_viscosity_and_artificial_stress(c);
  auto run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  scribesph::testing::randomise_velocities(p, 11, 20.0);
  run.solver->initialise();
  for (int s = 0; s < 50; ++s) run.solver->step();
  std::vector<Vec3> out = p.position;
  out.insert(out.end(), p.velocity.begin(), p.velocity.end());
  return out;
}

TEST(SolverDeterminism, BitIdenticalForOneAndTwoThreads) {
  const int saved = omp_get_max_threads();
  const std::vector<Vec3> one = run_with_threads(1);
  const std::vector<Vec3> two = run_with_threads(2);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one[i].x, two[i].x) << i;
    ASSERT_EQ(one[i].y, two[i].y) << i;
    ASSERT_EQ(one[i].z, two[i].z) << i;
  }
}

}  // namespace
