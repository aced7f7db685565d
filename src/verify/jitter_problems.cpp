// Verification of a jittered block ([workpiece.jitter], docs/studies.md, "The jitter amplitude"):
// what displacing the particles off the lattice does to the elastic response that every cut rests
// on. The gradient is corrected to first order (the patch test of solver_problems.cpp), so a linear
// velocity field must still give the exact stress on a jittered block; the bar's first free mode
// measures the effective Young's modulus, which the recommended amplitude must leave within 1 % of
// the lattice's. Larger amplitudes are measured and reported in the note.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "verify/blocks.hpp"
#include "verify/problems.hpp"

namespace scribesph::verify {
namespace {

setup::Case jittered(setup::Case c, double amplitude, unsigned long long seed = 1) {
  if (amplitude > 0.0) c.workpiece.jitter = setup::JitterSettings{amplitude, seed};
  return c;
}

// The patch test of blocks.hpp on `c`: the largest deviation from the closed form.
double patch_error_of(const setup::Case& c) {
  const Run run = patch_step(c);
  return patch_error(run.workpiece.particles, patch_stress());
}

double bar_youngs(const setup::Case& c) {
  Run run = make_run(c);
  return bar_modulus(run, c).youngs;
}

std::vector<Check> jitter_bar(bool quick) {
  const double recommended = geometry::recommended_jitter;
  const setup::Case patch = block_case(16, 12, 12);
  // The matrix-free test material's bar, 48 x 8 x 8 spacings (quick: 24 x 4 x 4) at 0.5 um.
  const setup::Case bar = quick ? block_case(48, 8, 8, 0.5e-6) : block_case(96, 16, 16, 0.5e-6);
  const double lattice = bar_youngs(bar);
  std::string others, patches;
  for (const double a : {0.02, 0.05, 0.1, 0.2, geometry::max_jitter}) {
    others += fmt::format("{}{}: {:+.2f} %", others.empty() ? "" : ", ", a, 100.0 * (bar_youngs(jittered(bar, a)) / lattice - 1.0));
    patches += fmt::format("{}{}: {:.1e}", patches.empty() ? "" : ", ", a, patch_error_of(jittered(patch, a)));
  }
  const double ratio = bar_youngs(jittered(bar, recommended)) / lattice;
  const double ratio_seed2 = bar_youngs(jittered(bar, recommended, 2)) / lattice;
  return {below(fmt::format("patch test, amplitude {}: largest |sigma_i - dt C:D| / largest component", recommended),
                patch_error_of(jittered(patch, recommended)), 1e-5, "",
                fmt::format("lattice {:.1e}; other amplitudes {}", patch_error_of(patch), patches)),
          within(fmt::format("bar E, amplitude {} / lattice (seed 1)", recommended), ratio, 1.0, 0.005, "",
                 fmt::format("seed 2: {:+.2f} %; other amplitudes (seed 1): {}", 100.0 * (ratio_seed2 - 1.0), others))};
}

const bool registered = register_problems({
    {"jitter_bar", 96, "Jittered block: the exact linear patch and the bar's modulus within 1 % at the recommended amplitude",
     &jitter_bar},
});

}  // namespace
}  // namespace scribesph::verify
