#pragma once
// Small blocks for the verification problems (`scribesph verify`, src/verify/problems.hpp) and the
// solver's tests, built through the real set-up path (setup::Case -> setup::build_workpiece ->
// sph::Solver), with or without a grain pressed or slid over them (contact::GrainContact built
// directly from a surface and a motion).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "contact/grain_contact.hpp"
#include "contact/rigid_surface.hpp"
#include "setup/build.hpp"
#include "setup/case.hpp"
#include "sph/solver.hpp"

namespace scribesph::verify {

// Linear elastic test material: E = 200 GPa, ν = 0.25, ρ = 3000 kg/m³, so K = E/(3(1−2ν)) =
// 133.33 GPa, G = E/(2(1+ν)) = 80 GPa, P-wave modulus K + 4G/3.
inline constexpr double test_density = 3000.0;
inline constexpr double test_youngs = 200e9;
inline constexpr double test_poisson = 0.25;
inline constexpr double test_bulk = test_youngs / (3.0 * (1.0 - 2.0 * test_poisson));
inline constexpr double test_shear = test_youngs / (2.0 * (1.0 + test_poisson));
inline constexpr double test_p_wave_modulus = test_bulk + 4.0 * test_shear / 3.0;

inline setup::MaterialSettings elastic_material(const std::string& name = "solid") {
  setup::MaterialSettings m;
  m.name = name;
  m.model = "elastic";
  m.overrides = {{"density", fmt::format("{}", test_density)},
                 {"youngs_modulus", fmt::format("{}", test_youngs)},
                 {"poisson_ratio", fmt::format("{}", test_poisson)}};
  return m;
}

// A block of nx × ny × nz particles at `spacing`, no fixed faces, no viscosity and no artificial
// stress unless the caller sets them.
inline setup::Case block_case(int nx, int ny, int nz, double spacing = 1e-6) {
  setup::Case c;
  c.source = "<verification block>";
  c.workpiece.size = {nx * spacing, ny * spacing, nz * spacing};
  c.workpiece.spacing = spacing;
  c.workpiece.material = "solid";
  c.workpiece.fixed = {};
  c.materials = {elastic_material()};
  c.solver.viscosity_alpha = 0.0;
  c.solver.viscosity_beta = 0.0;
  c.solver.artificial_stress = 0.0;
  return c;
}

// A block of nx × ny × nz fine spacings graded with `levels` levels around the fine box
// [0, fine_x] × the whole section (its top fine_depth only, when given), each level keeping
// `layers` layers (docs/grading.md).
inline setup::Case graded_block_case(int nx, int ny, int nz, double fine_x, int levels, int layers = 2,
                                     double spacing = 1e-6, double fine_depth = 0.0) {
  setup::Case c = block_case(nx, ny, nz, spacing);
  setup::GradingSettings g;
  g.levels = levels;
  g.layers = layers;
  g.fine_min = Vec3{0.0, -0.5 * ny * spacing, fine_depth > 0.0 ? -fine_depth : -nz * spacing};
  g.fine_max = Vec3{fine_x, 0.5 * ny * spacing, 0.0};
  c.workpiece.grading = g;
  return c;
}

// Switches on the dissipative and stabilising pair terms at their default strengths.
inline void with_viscosity_and_artificial_stress(setup::Case& c) {
  c.solver.viscosity_alpha = 1.0;
  c.solver.viscosity_beta = 2.0;
  c.solver.artificial_stress = 0.3;
}

// Gives every particle a random velocity, each component uniform in [−amplitude, amplitude].
inline void randomise_velocities(sph::Particles& p, unsigned seed, double amplitude) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (auto& v : p.velocity) v = {u(rng), u(rng), u(rng)};
}

struct Run {
  setup::Workpiece workpiece;
  std::unique_ptr<sph::Solver> solver;
};

inline Run make_run(const setup::Case& c) {
  Run r{setup::build_workpiece(c), nullptr};
  r.solver = std::make_unique<sph::Solver>(r.workpiece.particles, std::move(r.workpiece.materials),
                                           r.workpiece.solver);
  return r;
}

// One prescribed step of dt = 1e-13 s from rest under the linear velocity field v = A x + b (A full,
// not symmetric): the patch test of the stress (graded and jittered blocks). The corrected gradient
// is exact for a linear field, so every particle must get patch_stress(), dt (λ tr D I + 2G D),
// up to the material update's own difference from that small-strain formula (3.8e-7).
inline const Mat3 patch_gradient{{{{0.3, -1.2, 0.7}, {2.1, -0.4, 0.9}, {-0.8, 1.5, 0.25}}}};  // 1/us
inline constexpr double patch_dt = 1e-13;
inline Run patch_step(const setup::Case& c) {
  Run run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = patch_gradient * (p.position[i] * 1e6) + Vec3{4.0, -2.0, 1.0};
  run.solver->initialise();
  run.solver->advance_prescribed(patch_dt);
  return run;
}
inline SymTensor3 patch_stress() {
  const Mat3& a = patch_gradient;
  const double lambda = test_bulk - 2.0 * test_shear / 3.0, trace = (a(0, 0) + a(1, 1) + a(2, 2)) * 1e6;
  SymTensor3 e;
  e.xx = patch_dt * (lambda * trace + 2.0 * test_shear * a(0, 0) * 1e6);
  e.yy = patch_dt * (lambda * trace + 2.0 * test_shear * a(1, 1) * 1e6);
  e.zz = patch_dt * (lambda * trace + 2.0 * test_shear * a(2, 2) * 1e6);
  e.xy = patch_dt * test_shear * (a(0, 1) + a(1, 0)) * 1e6;
  e.yz = patch_dt * test_shear * (a(1, 2) + a(2, 1)) * 1e6;
  e.xz = patch_dt * test_shear * (a(0, 2) + a(2, 0)) * 1e6;
  return e;
}
// The largest |σ_i − reference| over particles and components, over the largest component of
// patch_stress() (NaN when a stress is NaN).
inline double patch_error(const sph::Particles& p, const SymTensor3& reference) {
  const SymTensor3 e = patch_stress();
  const double scale = std::max({std::fabs(e.xx), std::fabs(e.yy), std::fabs(e.zz), std::fabs(e.xy),
                                 std::fabs(e.yz), std::fabs(e.xz)});
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const SymTensor3 s = p.state[i].stress();
    for (const double d : {s.xx - reference.xx, s.yy - reference.yy, s.zz - reference.zz, s.xy - reference.xy,
                           s.yz - reference.yz, s.xz - reference.xz})
      worst = std::isnan(d) ? d : std::max(worst, std::fabs(d));
  }
  return worst / scale;
}

// The block of `c` with viscosity and artificial stress, free, given a random velocity field (±5 m/s,
// seed 7) and run for 200 steps: the change of Σ m v over Σ m |v| (the size of the momentum
// round-off is relative to this), and the largest von Mises stress at the end.
struct MomentumDrift {
  double relative = 0.0, max_stress = 0.0;
  std::size_t particles = 0;
};
inline MomentumDrift momentum_drift(setup::Case c) {
  with_viscosity_and_artificial_stress(c);
  Run run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  randomise_velocities(p, 7, 5.0);
  run.solver->initialise();
  const Vec3 m0 = run.solver->energy_momentum().momentum;
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) scale += p.mass[i] * norm(p.velocity[i]);
  for (int s = 0; s < 200; ++s) run.solver->step();
  const Vec3 m1 = run.solver->energy_momentum().momentum;
  double max_stress = 0.0;
  for (const auto& st : p.state) max_stress = std::max(max_stress, von_mises(st.stress()));
  return {norm(m1 - m0) / scale, max_stress, p.size()};
}

// A free-free longitudinal vibration of the bar of `c` (its length the block's size along x):
// v_x = cos(π x/L) m/s, run for three periods T = 2L/c_bar. The smallest kinetic energy and the
// largest |E − E0| over the run, both over E0, with E = kinetic + stored elastic energy.
struct VibrationEnergy {
  double min_kinetic = 0.0, max_deviation = 0.0;  // over E0
  const sph::Particles* particles = nullptr;       // valid while the Run lives
};
inline VibrationEnergy free_vibration_energy(Run& run, const setup::Case& c) {
  constexpr double pi = 3.14159265358979323846;
  sph::Particles& p = run.workpiece.particles;
  const double length = c.workpiece.size.x;
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = {1.0 * std::cos(pi * p.position[i].x / length), 0, 0};
  run.solver->initialise();
  const double e0 = run.solver->energy_momentum().total_kinetic() + run.solver->elastic_energy();
  const double period = 2.0 * length / std::sqrt(test_youngs / test_density);
  double max_dev = 0.0, min_kinetic = e0;
  while (run.solver->time() < 3.0 * period) {
    run.solver->step();
    const double ke = run.solver->energy_momentum().total_kinetic();
    const double e = ke + run.solver->elastic_energy();
    max_dev = std::max(max_dev, std::fabs(e - e0) / e0);
    min_kinetic = std::min(min_kinetic, ke);
  }
  return {min_kinetic / e0, max_dev, &p};
}

// The first free-free longitudinal mode of the bar of `run` (length L = c.workpiece.size.x): from
// v_x = cos(π x/L), the kinetic energy first vanishes at a quarter period T/4 = L/(2 c_bar). The time
// of that minimum (a parabola through the three steps around the smallest kinetic energy) gives
// E_bar = ρ̄ c_bar², ρ̄ the bar's mass over its volume.
struct BarModulus {
  double quarter_period = 0.0;  // s
  double youngs = 0.0;          // ρ̄ (L / (2 T/4))², Pa
  double density = 0.0;         // ρ̄
};
inline BarModulus bar_modulus(Run& run, const setup::Case& c) {
  constexpr double pi = 3.14159265358979323846;
  sph::Particles& p = run.workpiece.particles;
  const Vec3 size = c.workpiece.size;
  double mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = {std::cos(pi * p.position[i].x / size.x), 0, 0};
    mass += p.mass[i];
  }
  run.solver->initialise();
  double t[3] = {0, 0, 0}, ke[3] = {0, 0, 0};
  ke[2] = run.solver->energy_momentum().total_kinetic();
  for (;;) {  // until the kinetic energy rises again
    run.solver->step();
    t[0] = t[1], ke[0] = ke[1];
    t[1] = t[2], ke[1] = ke[2];
    t[2] = run.solver->time(), ke[2] = run.solver->energy_momentum().total_kinetic();
    if (t[0] > 0.0 && ke[2] > ke[1] && ke[1] <= ke[0]) break;
  }
  // The vertex of the parabola through the three points.
  const double a = (t[1] - t[0]) * (ke[1] - ke[2]), b = (t[1] - t[2]) * (ke[1] - ke[0]);
  const double vertex = t[1] - 0.5 * ((t[1] - t[0]) * a - (t[1] - t[2]) * b) / (a - b);
  const double density = mass / (size.x * size.y * size.z), speed = size.x / (2.0 * vertex);
  return {vertex, density * speed * speed, density};
}

struct GrainRun {
  setup::Workpiece workpiece;
  std::unique_ptr<contact::GrainContact> grain;
  std::unique_ptr<sph::Solver> solver;
};

inline GrainRun make_grain_run(const setup::Case& c, contact::RigidSurface surface,
                               const Vec3& reference_point, const contact::GrainPath& path,
                               const contact::PenaltyParameters& penalty) {
  GrainRun r{setup::build_workpiece(c), nullptr, nullptr};
  r.grain = std::make_unique<contact::GrainContact>(std::move(surface), reference_point, path, penalty,
                                                    r.workpiece.particles.size());
  r.solver = std::make_unique<sph::Solver>(r.workpiece.particles, std::move(r.workpiece.materials),
                                           r.workpiece.solver, r.grain.get());
  return r;
}

// A sphere of radius R whose reference point (the lowest point) starts at `start` and moves with
// `velocity`.
inline GrainRun make_sphere_run(const setup::Case& c, double radius, const Vec3& start, const Vec3& velocity,
                                const contact::PenaltyParameters& penalty) {
  return make_grain_run(c, contact::RigidSurface::sphere({0, 0, 0}, radius), {0, 0, -radius},
                        contact::GrainPath::straight(start, velocity), penalty);
}

// A sphere of radius `radius` coming down at `speed` onto the block of `run` (started at its top
// particle layer), sampled at the first step at which the contact radius sqrt(R d), d = speed t,
// reaches each of `contact_radii` (m): the depth, the force on the sphere and the largest
// penetration then; NaN for a radius not reached by twice the deepest one's depth.
struct IndentationSample {
  double depth = std::numeric_limits<double>::quiet_NaN();
  double force = std::numeric_limits<double>::quiet_NaN();
  double penetration = std::numeric_limits<double>::quiet_NaN();
};
inline std::vector<IndentationSample> indentation_samples(GrainRun& run, double radius, double speed,
                                                          const std::vector<double>& contact_radii) {
  std::vector<IndentationSample> samples;
  const double deepest = contact_radii.back() * contact_radii.back() / radius;
  while (samples.size() < contact_radii.size() && run.solver->time() < 2.0 * deepest / speed) {
    run.solver->step();
    const double d = speed * run.solver->time();
    if (std::sqrt(radius * d) < contact_radii[samples.size()]) continue;
    samples.push_back({d, run.grain->force_on_grain().z, run.grain->max_penetration()});
  }
  samples.resize(contact_radii.size());
  return samples;
}

}  // namespace scribesph::verify
