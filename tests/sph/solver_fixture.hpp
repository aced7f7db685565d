#pragma once
// The solver tests' blocks are the verification problems' (src/verify/blocks.hpp): one set-up for
// both `scribesph verify` and the tests.
#include "verify/blocks.hpp"

namespace scribesph::testing {

using verify::block_case;
using verify::elastic_material;
using verify::make_run;
using verify::randomise_velocities;
using verify::Run;
using verify::test_bulk;
using verify::test_density;
using verify::test_p_wave_modulus;
using verify::test_poisson;
using verify::test_shear;
using verify::test_youngs;
using verify::with_viscosity_and_artificial_stress;

}  // namespace scribesph::testing
