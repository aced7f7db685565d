// Conservation and consistency of the SPH discretisation, as problems of `scribesph verify`
// (src/verify/solver_problems.cpp holds their set-up, measures and tolerances; these tests run the
// same functions):
//  - patch test: a linear velocity field gives the exact velocity gradient at every particle,
//    surface and corner particles included;
//  - linear momentum of a free body with internal stresses is conserved to round-off;
//  - the total energy (kinetic + stored elastic) of a free elastic vibration without artificial
//    viscosity drifts by less than 1 % over several periods;
//  - an impulsive start keeps kinetic + internal energy to second order in dt.
// That results are bit-for-bit identical for 1 and 2 threads (verify's threads_state) runs in the
// suite as `scribesph verify --quick` (ctest verify.quick), not a second time here.
#include <gtest/gtest.h>

#include "verify/check_expectations.hpp"
#include "verify/problems.hpp"

namespace {
using namespace scribesph;
using scribesph::testing::expect_all_pass;

TEST(SolverPatch, LinearVelocityGivesExactGradientEverywhere) {
  expect_all_pass(verify::run_problem("patch", false));
}

// A free block given a random velocity field: stresses develop everywhere; the sum of m v must not
// change beyond round-off (pair forces are exact negatives of each other).
TEST(SolverConservation, LinearMomentumToRoundOff) {
  expect_all_pass(verify::run_problem("momentum_free", false));
}

// Free-free longitudinal vibration of a bar: kinetic + stored elastic energy within 1 % over three
// periods, the energy going back and forth between the two forms.
TEST(SolverConservation, ElasticVibrationEnergy) {
  expect_all_pass(verify::run_problem("energy_free", false));
}

// An impulsive start (a patch at 50 m/s into a held block): kinetic + internal energy within 2 % at
// the default CFL, the error second order in dt (the dissipative terms' heat counted on the kicks).
TEST(SolverConservation, ImpulsiveStartEnergySecondOrder) {
  expect_all_pass(verify::run_problem("impact_energy", false));
}

}  // namespace
