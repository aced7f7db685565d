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

// The largest deviation of any particle's stress after one step of the linear field v = A x + b from
// the closed form dt C : sym(A), over the largest component.
double patch_error(const setup::Case& c) {
  const Mat3 a{{{{0.3, -1.2, 0.7}, {2.1, -0.4, 0.9}, {-0.8, 1.5, 0.25}}}};  // 1/us
  constexpr double dt = 1e-13;
  Run run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = a * (p.position[i] * 1e6) + Vec3{4.0, -2.0, 1.0};
  run.solver->initialise();
  run.solver->advance_prescribed(dt);
  const double lambda = test_bulk - 2.0 * test_shear / 3.0, trace = (a(0, 0) + a(1, 1) + a(2, 2)) * 1e6;
  SymTensor3 e;
  e.xx = dt * (lambda * trace + 2.0 * test_shear * a(0, 0) * 1e6);
  e.yy = dt * (lambda * trace + 2.0 * test_shear * a(1, 1) * 1e6);
  e.zz = dt * (lambda * trace + 2.0 * test_shear * a(2, 2) * 1e6);
  e.xy = dt * test_shear * (a(0, 1) + a(1, 0)) * 1e6;
  e.yz = dt * test_shear * (a(1, 2) + a(2, 1)) * 1e6;
  e.xz = dt * test_shear * (a(0, 2) + a(2, 0)) * 1e6;
  const double scale = std::max({std::fabs(e.xx), std::fabs(e.yy), std::fabs(e.zz), std::fabs(e.xy),
                                 std::fabs(e.yz), std::fabs(e.xz)});
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const SymTensor3 s = p.state[i].stress();
    for (const double d : {s.xx - e.xx, s.yy - e.yy, s.zz - e.zz, s.xy - e.xy, s.yz - e.yz, s.xz - e.xz})
      worst = std::isnan(d) ? d : std::max(worst, std::fabs(d));
  }
  return worst / scale;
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
    patches += fmt::format("{}{}: {:.1e}", patches.empty() ? "" : ", ", a, patch_error(jittered(patch, a)));
  }
  const double ratio = bar_youngs(jittered(bar, recommended)) / lattice;
  const double ratio_seed2 = bar_youngs(jittered(bar, recommended, 2)) / lattice;
  return {below(fmt::format("patch test, amplitude {}: largest |sigma_i - dt C:D| / largest component", recommended),
                patch_error(jittered(patch, recommended)), 1e-5, "",
                fmt::format("lattice {:.1e}; other amplitudes {}", patch_error(patch), patches)),
          within(fmt::format("bar E, amplitude {} / lattice (seed 1)", recommended), ratio, 1.0, 0.005, "",
                 fmt::format("seed 2: {:+.2f} %; other amplitudes (seed 1): {}", 100.0 * (ratio_seed2 - 1.0), others))};
}

const bool registered = register_problems({
    {"jitter_bar", 96, "Jittered block: the exact linear patch and the bar's modulus within 1 % at the recommended amplitude",
     &jitter_bar},
});

}  // namespace
}  // namespace scribesph::verify
