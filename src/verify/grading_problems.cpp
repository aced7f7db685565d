// Verification problems of the graded block (docs/grading.md, "Verification"): the solver with a
// smoothing length per particle, h_ij = (h_i + h_j)/2 on every pair, on blocks of the elastic test
// material (verify/blocks.hpp) whose fine box covers part of the block and whose other cubes are
// coarser levels. The same measures as the uniform block's problems (solver_problems.cpp), with the
// level interfaces inside the body.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "contact/penalty.hpp"
#include "material/homogenise.hpp"
#include "verify/blocks.hpp"
#include "verify/problems.hpp"

namespace scribesph::verify {
namespace {

// How many particles have a smoothing length other than the finest: the block must be graded.
std::size_t coarse_particles(const sph::Particles& p) {
  const double h = *std::min_element(p.smoothing_length.begin(), p.smoothing_length.end());
  return static_cast<std::size_t>(
      std::count_if(p.smoothing_length.begin(), p.smoothing_length.end(), [&](double x) { return x != h; }));
}

// Patch test across levels: the field of patch_step on a 16 × 12 × 12 block with three levels (1, 2,
// 4 µm). The corrected gradient is exact for a linear field at every particle whatever the weights,
// so every particle, fine, coarse, at the interfaces and on the surfaces, gets the stress the uniform
// block's particles get: the largest difference within 1e-9 of the largest component, and that
// stress dt (λ tr D I + 2G D) up to the material update's own difference from that small-strain
// formula (3.8e-7, the same on the uniform block: within 1e-5).
std::vector<Check> graded_patch(bool /*quick*/) {
  const Run graded = patch_step(graded_block_case(16, 12, 12, 6e-6, 3));
  const Run uniform = patch_step(block_case(16, 12, 12));
  const sph::Particles& p = graded.workpiece.particles;
  return {above("particles on the coarser levels", static_cast<double>(coarse_particles(p)), 0.5, "",
                fmt::format("of {}", p.size())),
          below("largest |sigma_i - sigma_uniform| / largest component",
                patch_error(p, uniform.workpiece.particles.state[0].stress()), 1e-9, "",
                fmt::format("{} particles, 3 levels", p.size())),
          below("largest |sigma_i - dt C:D| / largest component (the closed form)", patch_error(p, patch_stress()),
                1e-5)};
}

// A free graded block with random velocities, viscosity and artificial stress: every pair term is
// antisymmetric with h_ij, so Σ m v stays to round-off (as the uniform block's momentum_free).
std::vector<Check> graded_momentum(bool /*quick*/) {
  const MomentumDrift d = momentum_drift(graded_block_case(16, 12, 12, 6e-6, 3));
  return {above("largest von Mises stress (the body carries internal stresses)", d.max_stress, 1e6, "Pa"),
          below("|sum m v (200 steps) - sum m v (0)| / sum m |v|", d.relative, 1e-13, "",
                fmt::format("{} particles, 3 levels", d.particles))};
}

// The free-free vibration of energy_free on a graded bar (48 × 8 × 8, fine over the first half, 2 µm
// over the rest): kinetic + stored elastic energy within 1 % over three periods, as on the uniform bar.
std::vector<Check> graded_energy(bool /*quick*/) {
  const setup::Case c = graded_block_case(48, 8, 8, 24e-6, 2);
  Run run = make_run(c);
  const VibrationEnergy e = free_vibration_energy(run, c);
  return {below("smallest kinetic energy / E0 (energy went back and forth)", e.min_kinetic, 0.2),
          below("largest |E - E0| / E0 over three periods", e.max_deviation, 0.01, "",
                fmt::format("{} particles, {} on the coarse level", e.particles->size(), coarse_particles(*e.particles)))};
}

// The mean axial velocity of the particles within half a fine spacing of the plane x = x_probe.
double section_velocity(const sph::Particles& p, double x_probe, double half_width) {
  double sum = 0.0, mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::fabs(p.position[i].x - x_probe) > half_width) continue;
    sum += p.mass[i] * p.velocity[i].x;
    mass += p.mass[i];
  }
  return mass > 0.0 ? sum / mass : std::numeric_limits<double>::quiet_NaN();
}

// The velocity history at the probe of a Gaussian velocity pulse in a free bar of `nx` × 8 × 8 fine
// spacings, uniform (levels = 1) or graded with the coarse level beyond x = interface.
std::vector<double> pulse_history(int levels, int nx, double interface, double x0, double width, double x_probe,
                                  double end_time) {
  const double dp = 1e-6;
  setup::Case c = levels > 1 ? graded_block_case(nx, 8, 8, interface, levels, 4) : block_case(nx, 8, 8);
  c.solver.viscosity_alpha = 0.2;  // a little damping of the ringing behind the pulse, as in the bar tests
  c.solver.viscosity_beta = 0.0;
  Run run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double u = (p.position[i].x - x0) / width;
    p.velocity[i] = {std::exp(-u * u), 0.0, 0.0};
  }
  run.solver->initialise();
  std::vector<double> history;
  while (run.solver->time() < end_time) {
    run.solver->step();
    history.push_back(section_velocity(p, x_probe, 0.5 * dp));
  }
  return history;
}

// A P-wave pulse crossing a 2 : 1 level interface. A Gaussian velocity pulse (1/e half-width 16 µm:
// its wavelengths are 12 coarse spacings and more) starts in the fine half of a 320 × 8 × 8 µm bar,
// 100 µm before the interface at x = 160 µm; the probe's section is 50 µm before it. What the graded
// bar records there minus what the uniform fine bar records is the interface's reflection (and what
// the coarse half sends back, which cannot arrive before the pulse has gone to the far end and back:
// the window stops before that). Its largest value over the incident pulse's peak at the probe: at
// most 2 %.
std::vector<Check> graded_wave(bool /*quick*/) {
  const double dp = 1e-6, interface = 160 * dp, x0 = 60 * dp, x_probe = 110 * dp, width = 16 * dp;
  const double c_bar = std::sqrt(test_youngs / test_density);
  // The transmitted pulse reaches the far end (320 um) and comes back to the probe: 260 + 210 um.
  const double end_time = 400 * dp / c_bar;
  const std::vector<double> uniform = pulse_history(1, 320, interface, x0, width, x_probe, end_time);
  const std::vector<double> graded = pulse_history(2, 320, interface, x0, width, x_probe, end_time);
  const std::size_t n = std::min(uniform.size(), graded.size());
  double peak = 0.0, difference = 0.0;
  for (std::size_t s = 0; s < n; ++s) {
    peak = std::max(peak, std::fabs(uniform[s]));
    const double d = std::fabs(graded[s] - uniform[s]);
    difference = std::isnan(d) ? d : std::max(difference, d);
  }
  return {below("largest |v_graded - v_uniform| at the probe / incident peak", difference / peak, 0.02, "",
                fmt::format("{} steps; incident peak {:.3f} m/s", n, peak))};
}

// The forces of the sphere of `hertz` (contact_problems.cpp) coming down on a 24 × 24 × 20 block
// held at its bottom, uniform (levels = 1) or graded with the fine box 16 × 16 × 8 spacings around the
// contact and 2 µm cubes beyond, at contact radii of 4, 4.5 and 5 spacings.
std::vector<IndentationSample> sphere_on_block(int levels) {
  const double dp = 1e-6;
  const int nxy = 24, nz = 20;
  setup::Case c = block_case(nxy, nxy, nz, dp);
  if (levels > 1) {
    setup::GradingSettings g;
    g.levels = levels;
    g.layers = 2;
    g.fine_min = Vec3{4 * dp, -8 * dp, -8 * dp};
    g.fine_max = Vec3{20 * dp, 8 * dp, 0.0};
    c.workpiece.grading = g;
  }
  c.workpiece.fixed = {"bottom"};
  with_viscosity_and_artificial_stress(c);
  const double radius = 12 * dp, speed = 0.02 * std::sqrt(test_p_wave_modulus / test_density);
  const contact::PenaltyParameters k = contact::default_penalty_parameters(test_p_wave_modulus, dp, 0.0);
  GrainRun run = make_sphere_run(c, radius, {0.5 * nxy * dp, 0.0, -0.5 * dp}, {0, 0, -speed}, k);
  if (levels > 1) run.grain->grade_stiffness(c.solver.smoothing_factor * dp);
  run.solver->initialise();
  return indentation_samples(run, radius, speed, {4 * dp, 4.5 * dp, 5 * dp});
}

// Hertz indentation of a graded block: the force within 3 % of the uniform fine block's at the same
// contact radius (the closed form itself is `hertz`'s check; here the graded block must reproduce
// the fine one, its coarse cubes only carrying the load to the support).
std::vector<Check> graded_hertz(bool /*quick*/) {
  const std::vector<IndentationSample> uniform = sphere_on_block(1);
  const std::vector<IndentationSample> graded = sphere_on_block(2);
  std::vector<Check> out;
  const double radii[] = {4.0, 4.5, 5.0};
  for (std::size_t k = 0; k < uniform.size(); ++k) {
    // Both at the depth of the uniform block's sample: the force grows as d^1.5 between the steps.
    const double ratio = graded[k].force / uniform[k].force * std::pow(uniform[k].depth / graded[k].depth, 1.5);
    out.push_back(within(fmt::format("F_graded / F_uniform at a = {:.1f} spacings", radii[k]), ratio, 1.0, 0.03, "",
                         fmt::format("F_uniform = {:.4g} N", uniform[k].force)));
  }
  return out;
}

// The homogenised material of the coarse levels (material/homogenise.hpp) against a fibre-resolved
// bar. The two phases are the paper's SiC matrix and fibre, elastic (Table 1: K = 220 GPa both,
// G = 170 and 56.67 GPa, ρ = 3163 and 2370 kg/m³); the fibres 3 µm across at 4 µm pitch (6 particles
// across, 2 across the gap) in a 48 × 8 × 8 µm bar at 0.5 µm. The first free-free mode gives each
// bar's Young's modulus (blocks.hpp, bar_modulus), divided by what the matrix-only bar gives over
// its closed form (the discretisation's own factor, itself checked within 2 %). Whatever the fibres'
// direction, the composite's directional modulus lies between the Reuss and Voigt bounds of the
// measured fibre ratio (Hill 1952); the Hill mean the coarse levels carry is measured against the
// bar with the fibres along it and across it.
setup::MaterialSettings elastic_phase(const std::string& name, double bulk, double shear, double density) {
  setup::MaterialSettings m;
  m.name = name;
  m.model = "elastic";
  m.overrides = {{"density", fmt::format("{}", density)},
                 {"bulk_modulus", fmt::format("{}", bulk)},
                 {"shear_modulus", fmt::format("{}", shear)}};
  return m;
}

double youngs_of(const material::ElasticModuli& m) { return 9.0 * m.bulk * m.shear / (3.0 * m.bulk + m.shear); }

std::vector<Check> homogenised_bar(bool /*quick*/) {
  const material::ElasticModuli matrix{220e9, 170e9, 3163.0}, fiber{220e9, 56.67e9, 2370.0};
  const double dp = 0.5e-6;
  const auto bar = [&](const char* orientation, const material::ElasticModuli* single, double* ratio) {
    setup::Case c = block_case(96, 16, 16, dp);
    const material::ElasticModuli& m = single ? *single : matrix;
    c.materials = {elastic_phase("solid", m.bulk, m.shear, m.density)};
    if (orientation) {
      c.materials.push_back(elastic_phase("fiber", fiber.bulk, fiber.shear, fiber.density));
      setup::FiberSettings f;
      f.material = "fiber";
      f.diameter = 3e-6;
      f.pitch = 4e-6;
      f.orientation = std::string(orientation) == "longitudinal" ? setup::FiberOrientation::longitudinal
                                                                 : setup::FiberOrientation::transversal;
      c.workpiece.fibers = f;
    }
    Run run = make_run(c);
    if (ratio) *ratio = run.workpiece.fiber_ratio.value_or(0.0);
    return bar_modulus(run, c).youngs;
  };
  const double factor = bar(nullptr, nullptr, nullptr) / youngs_of(matrix);
  double phi_along = 0.0, phi_across = 0.0;
  const double along = bar("longitudinal", nullptr, &phi_along) / factor;
  const double across = bar("transversal", nullptr, &phi_across) / factor;
  std::vector<Check> out;
  out.push_back(within("matrix bar: E measured / E closed form", factor, 1.0, 0.02));
  for (const auto& [name, e, phi] : {std::tuple{"fibres along the bar", along, phi_along},
                                     std::tuple{"fibres across the bar", across, phi_across}}) {
    const double lo = youngs_of(material::reuss_moduli(fiber, matrix, phi));
    const double hi = youngs_of(material::voigt_moduli(fiber, matrix, phi));
    const material::ElasticModuli hill = material::hill_moduli(fiber, matrix, phi);
    const double e_hill = bar(nullptr, &hill, nullptr) / factor;
    const std::string details =
        fmt::format("fibre ratio {:.4f}; E {:.1f} GPa, Reuss {:.1f}, Voigt {:.1f}; the Hill bar {:.1f} GPa: its wave "
                    "speed {:+.2f} % from the resolved bar's",
                    phi, e * 1e-9, lo * 1e-9, hi * 1e-9, e_hill * 1e-9,
                    100.0 * (std::sqrt(e_hill * (phi * fiber.density + (1 - phi) * matrix.density) /
                                       (hill.density * e)) -
                             1.0));
    out.push_back(above(fmt::format("{}: E / E_Reuss", name), e / lo, 1.0, "", details));
    out.push_back(below(fmt::format("{}: E / E_Voigt", name), e / hi, 1.0, "", details));
  }
  return out;
}

const bool registered = register_problems({
    {"graded_patch", 90, "Graded block: a linear velocity field gives the exact stress on every level",
     &graded_patch},
    {"graded_momentum", 91, "Graded block: linear momentum of a free block with internal stresses",
     &graded_momentum},
    {"graded_energy", 92, "Graded bar: kinetic + elastic energy of a free vibration over three periods",
     &graded_energy},
    {"graded_wave", 93, "Graded bar: a P-wave pulse crossing a 2:1 level interface reflects at most 2 %",
     &graded_wave},
    {"graded_hertz", 94, "Graded block: Hertz indentation within 3 % of the uniform fine block's force",
     &graded_hertz},
    {"homogenised_bar", 95, "Homogenised coarse level: fibre-resolved bars between the Reuss and Voigt bounds",
     &homogenised_bar},
});

}  // namespace
}  // namespace scribesph::verify
