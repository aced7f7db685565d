#pragma once
// The verification problems of `scribesph verify`: each sets up its case in code (no file is read,
// so an installed binary runs them alone), measures, and returns one Check per assertion. The test
// suite runs the same functions by name (tests/sph, tests/contact, tests/material) or runs
// `scribesph verify --quick` (ctest verify.quick). docs/verify.md gives each problem's closed form,
// its source and why its tolerance is what it is.
//
// Each family's file registers its problems (as the sub-commands and the material models do):
//   const bool registered = register_problems({{"hertz", 100, "Hertz indentation ...", &hertz}, ...});
// so adding a problem is adding a function and its line there. `quick` selects a coarser variant
// where one exists (the cantilever); the other problems are the same in both modes.
//   jh2_paths.cpp         JH-2 material paths against closed forms (order 10-19)
//   solver_problems.cpp   the SPH solver: patch test, P-wave speed, cantilever, JH-2 block,
//                         conservation, threads (order 20-89)
//   grading_problems.cpp  the graded block: patch test, momentum, energy, a wave across a level
//                         interface (order 90-99)
//   contact_problems.cpp  the grain's contact with the solver: Hertz, Coulomb, conservation,
//                         threads (order 100-199)
#include <string>
#include <vector>

#include "verify/check.hpp"

namespace scribesph::verify {

struct Problem {
  std::string name;   // for --only and the table: "hertz", "p_wave", ...
  int order = 0;      // position in the table
  std::string title;  // one line: what is compared with what
  std::vector<Check> (*run)(bool quick) = nullptr;
};

bool register_problems(const std::vector<Problem>& family);
// Every registered problem, in the table's order.
const std::vector<Problem>& problems();
// The problem's checks; throws std::invalid_argument for a name no problem has.
std::vector<Check> run_problem(const std::string& name, bool quick);

}  // namespace scribesph::verify
