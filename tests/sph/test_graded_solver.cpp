// The solver on a graded block (docs/grading.md, "Verification"), as problems of `scribesph verify`
// (src/verify/grading_problems.cpp holds their set-up, measures and tolerances):
//  - patch test across levels: a linear velocity field gives the closed-form stress at every particle;
//  - linear momentum of a free graded block with internal stresses conserved to round-off;
//  - kinetic + elastic energy of a free vibration of a graded bar within 1 % over three periods.
// The longer two, a P-wave pulse crossing a 2 : 1 interface (graded_wave) and Hertz indentation of a
// graded block against the uniform one (graded_hertz), run in the suite as part of `scribesph verify
// --quick` (ctest verify.quick), as the uniform block's p_wave and hertz do, not a second time here.
#include <gtest/gtest.h>

#include "verify/check_expectations.hpp"
#include "verify/problems.hpp"

namespace {
using scribesph::testing::expect_all_pass;
namespace verify = scribesph::verify;

TEST(GradedSolver, PatchTestAcrossLevels) { expect_all_pass(verify::run_problem("graded_patch", false)); }
TEST(GradedSolver, LinearMomentumToRoundOff) { expect_all_pass(verify::run_problem("graded_momentum", false)); }
TEST(GradedSolver, FreeVibrationEnergy) { expect_all_pass(verify::run_problem("graded_energy", false)); }


}  // namespace
