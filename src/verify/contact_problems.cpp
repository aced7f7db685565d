// Verification problems of the grain's contact (contact::GrainContact, the penalty law of
// contact/penalty.hpp at its default stiffness k = (K + 4G/3) Δp) through sph::Solver, on the
// elastic test material of verify/blocks.hpp at Δp = 1 µm. docs/verify.md and docs/verification.md
// ("Hertz contact", "Other contact checks") have the studies behind each set-up and tolerance.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "contact/penalty.hpp"
#include "verify/blocks.hpp"
#include "verify/problems.hpp"

namespace scribesph::verify {
namespace {
constexpr double spacing = 1e-6;
constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();
double wave_speed() { return std::sqrt(test_p_wave_modulus / test_density); }  // P-wave, 9.13 km/s

// A sphere of R = 12 spacings diving along x at slope `slope` (depth grows by `slope` per unit of
// travel) into a block from its top particle layer at x = x0.
GrainRun diving_sphere(const setup::Case& c, double x0, double speed, double slope,
                       const contact::PenaltyParameters& k) {
  const Vec3 velocity = speed / std::sqrt(1.0 + slope * slope) * Vec3{1.0, 0.0, -slope};
  return make_sphere_run(c, 12 * spacing, {x0, 0.0, -0.5 * spacing}, velocity, k);
}

// Hertz (1882): a rigid sphere of radius R pressed a depth d into an elastic half-space carries
// F = 4/3 E* sqrt(R) d^1.5 with E* = E/(1 − ν²), over a contact radius a = sqrt(R d). The sphere
// (analytic surface, R = 12 spacings) comes down at 2 % of the P-wave speed (quasi-static: 1 % gives
// forces within 2.5 %) onto a 21 × 21 × 20 block with its bottom fixed; d counts from the top particle
// layer. Checked where the contact radius is 4, 4.5 and 5 spacings (a/R = 0.33–0.42, where Hertz's
// paraboloid is within 2 % of Sneddon's exact sphere). The block is only about 4a deep: its fixed
// bottom stiffens it by 20–26 % (bonded-layer theory) while the free sides and the penalty layer
// soften it; measured 1.04–1.11, tolerance 15 %.
std::vector<Check> hertz_indentation(bool /*quick*/) {
  const int nxy = 21, nz = 20;
  setup::Case c = block_case(nxy, nxy, nz, spacing);
  c.workpiece.fixed = {"bottom"};
  with_viscosity_and_artificial_stress(c);
  const double radius = 12 * spacing, speed = 0.02 * wave_speed();
  const contact::PenaltyParameters k = contact::default_penalty_parameters(test_p_wave_modulus, spacing, 0.0);
  GrainRun run = make_sphere_run(c, radius, {0.5 * nxy * spacing, 0.0, -0.5 * spacing}, {0, 0, -speed}, k);
  run.solver->initialise();
  const double estar = test_youngs / (1.0 - test_poisson * test_poisson);
  const std::vector<double> radii{4.0, 4.5, 5.0};  // a / Δp
  std::vector<double> contact_radii;
  for (const double a : radii) contact_radii.push_back(a * spacing);
  const std::vector<IndentationSample> samples = indentation_samples(run, radius, speed, contact_radii);
  std::vector<Check> out;
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const std::string name = fmt::format("F / F_Hertz at a = {:.1f} spacings", radii[k]);
    const IndentationSample& s = samples[k];
    if (std::isnan(s.force)) {
      out.push_back(within(name, not_measured, 1.0, 0.15, "", "the sphere did not get that deep"));
      continue;
    }
    const double hertz = 4.0 / 3.0 * estar * std::sqrt(radius) * std::pow(s.depth, 1.5);
    out.push_back(within(name, s.force / hertz, 1.0, 0.15, "",
                         fmt::format("d = {:.3f} spacings, F = {:.4g} N, largest penetration {:.3f} spacings",
                                     s.depth / spacing, s.force, s.penetration / spacing)));
  }
  return out;
}

// Coulomb: once every contact slips, each particle's tangential force is μ times its normal force
// against the sliding, so a shallow sphere (R = 12 spacings, diving at slope 0.1 to a depth of one
// spacing) sliding over a 24 × 14 × 10 elastic block at 5 % of the P-wave speed feels F_t/F_n = μ
// (the normals' horizontal components cancel over a Hertzian patch: no ploughing in elasticity).
// The mean over the last quarter of the travel (developed sliding), μ = 0.35, tolerance 5 %.
std::vector<Check> coulomb_ratio(bool /*quick*/) {
  setup::Case c = block_case(24, 14, 10, spacing);
  c.workpiece.fixed = {"bottom"};
  with_viscosity_and_artificial_stress(c);
  const double mu = 0.35, slope = 0.1, speed = 0.05 * wave_speed();
  const contact::PenaltyParameters k = contact::default_penalty_parameters(test_p_wave_modulus, spacing, mu);
  GrainRun run = diving_sphere(c, 6 * spacing, speed, slope, k);
  run.solver->initialise();
  const double travel = 10 * spacing;  // to a depth of 1 spacing, a = 3.5 spacings
  double ratio_sum = 0.0;
  int samples = 0;
  while (speed * run.solver->time() < travel) {
    run.solver->step();
    if (speed * run.solver->time() < 0.75 * travel) continue;
    const Vec3 f = run.grain->force_on_grain();
    ratio_sum += -f.x / f.z;
    ++samples;
  }
  if (samples <= 10)
    return {within("(F_t / F_n) / mu", not_measured, 1.0, 0.05, "", fmt::format("only {} samples", samples))};
  const double ratio = ratio_sum / samples;
  return {within("(F_t / F_n) / mu", ratio / mu, 1.0, 0.05, "",
                 fmt::format("F_t/F_n = {:.4f} over {} steps, mu = {:.2f}, F_n = {:.4g} N", ratio, samples,
                             mu, run.grain->force_on_grain().z))};
}

// Newton's third law through the integrator: the impulse the grain receives (the trapezoidal sum of
// its force with the solver's steps, what the leapfrog's half kicks deliver) plus the change of
// the workpiece's momentum equals the impulse of the supports on the fixed particles, to round-off.
// A sphere (R = 6 spacings, friction 0.35) scribes a 20 x 12 x 8 elastic block with fixed bottom,
// back and sides along its middle, one spacing deep, for its whole travel: until its front is three
// spacings from the fixed back layer, as close as the set-up lets a grain come
// (setup/fixed_faces.hpp). It touches no fixed particle; the supports take their impulse through
// the material. Before 2026-12-21 it ran 2.5 spacings deep and going down, at y = 5.5 spacings
// against the fixed side (touching fixed particles, which the set-up now refuses), and blew up
// after 15 ns, so the check stopped at 12 ns: the elastic block, which cannot fail, was ploughed
// into the supports (docs/robustness.md, "The random-case soak").
std::vector<Check> momentum_with_grain(bool /*quick*/) {
  setup::Case c = block_case(20, 12, 8, spacing);
  c.workpiece.fixed = {"bottom", "back", "left", "right"};
  with_viscosity_and_artificial_stress(c);
  const contact::PenaltyParameters k =
      contact::default_penalty_parameters(test_p_wave_modulus, spacing, 0.35);
  const double radius = 6 * spacing, speed = 0.05 * wave_speed();
  GrainRun run = make_sphere_run(c, radius, {-radius, 0.0, -1.0 * spacing}, {speed, 0.0, 0.0}, k);
  const double end_time = (19.5 - 3.0) * spacing / speed;  // the front from x = 0 to 3 spacings from x = 19.5
  const sph::Particles& p = run.workpiece.particles;
  run.solver->initialise();
  const Vec3 p0 = run.solver->energy_momentum().momentum;
  Vec3 impulse;
  double scale = 0.0;
  std::size_t fixed_touched = 0;
  std::string blow_up;
  while (run.solver->time() < end_time) {
    const Vec3 before = run.grain->force_on_grain();
    const double dt = run.solver->dt();
    run.solver->step();
    const Vec3 after = run.grain->force_on_grain();
    impulse += 0.5 * dt * (before + after);
    scale += 0.5 * dt * (norm(before) + norm(after));
    const auto& forces = run.grain->contact_state().particle_force;
    for (std::size_t i = 0; i < forces.size(); ++i)
      if (p.is_fixed(i) && norm(forces[i]) > 0.0) ++fixed_touched;
    if (const auto bad = run.solver->check_health()) {
      blow_up = fmt::format("blow-up at step {}, t = {:.4g} s: {} (particle {})", run.solver->steps(),
                            run.solver->time(), bad->quantity, bad->particle);
      break;
    }
  }
  const Vec3 dp = run.solver->energy_momentum().momentum - p0;
  const Vec3 reaction = run.solver->fixed_reaction_impulse();
  const double residual = norm(impulse + dp - reaction);
  const double relative = blow_up.empty() && scale > 0.0 ? residual / scale : not_measured;
  const double supports_share = norm(impulse) > 0.0 ? norm(reaction) / norm(impulse) : 0.0;
  return {within("simulated time / end time", blow_up.empty() ? run.solver->time() / end_time : not_measured, 1.0,
                 0.01, "", blow_up.empty() ? fmt::format("{} steps to t = {:.4g} s", run.solver->steps(), end_time)
                                           : blow_up),
          below("fixed particles the grain touched (step-particle pairs)", static_cast<double>(fixed_touched), 0.5),
          above("|I_supports| / |I_grain| (the supports carry the load)", supports_share, 0.1),
          below("|I_grain + dp - I_supports| / sum |F| dt", relative, 1e-10, "",
                blow_up.empty()
                    ? fmt::format("|I_grain| = {:.4g} N s, |dp| = {:.4g} N s, |I_supports| = {:.4g} N s",
                                  norm(impulse), norm(dp), norm(reaction))
                    : blow_up)};
}

// Without friction and without artificial viscosity nothing dissipates: the work the grain does goes
// into kinetic and internal energy and the penalty springs, W = K + U + E_springs. A sphere
// (R = 8 spacings) pressed 1.5 spacings into a 15 × 15 × 10 block at 2 % of the P-wave speed; the
// balance from a depth of 0.5 spacings on (relative to a work that has built up), tolerance 3 %.
std::vector<Check> energy_with_grain(bool /*quick*/) {
  const int nxy = 15, nz = 10;
  setup::Case c = block_case(nxy, nxy, nz, spacing);  // no viscosity, no artificial stress
  c.workpiece.fixed = {"bottom"};
  const double radius = 8 * spacing, speed = 0.02 * wave_speed();
  const contact::PenaltyParameters k = contact::default_penalty_parameters(test_p_wave_modulus, spacing, 0.0);
  GrainRun run = make_sphere_run(c, radius, {0.5 * nxy * spacing, 0.0, -0.5 * spacing}, {0, 0, -speed}, k);
  run.solver->initialise();
  double worst = 0.0, worst_without_springs = 0.0;
  while (speed * run.solver->time() < 1.5 * spacing) {
    run.solver->step();
    const sph::EnergyMomentum e = run.solver->energy_momentum();
    const double w = run.grain->contact_work();
    if (speed * run.solver->time() < 0.5 * spacing) continue;
    const double balance = e.total_kinetic() + e.total_internal() + run.grain->spring_energy() - w;
    worst = std::isnan(balance) ? balance : std::max(worst, std::abs(balance) / w);
    worst_without_springs =
        std::max(worst_without_springs, std::abs(e.total_kinetic() + e.total_internal() - w) / w);
  }
  return {below("largest |K + U + E_springs - W| / W", worst, 0.03, "",
                fmt::format("without the springs' energy {:.4f}", worst_without_springs))};
}

// The grain force and work of each of 80 steps of a sphere diving (slope 0.5, friction 0.35) into a
// 12 × 8 × 6 block, as doubles.
std::vector<double> grain_history_with_threads(int threads, double* last_force) {
  omp_set_num_threads(threads);
  setup::Case c = block_case(12, 8, 6, spacing);
  c.workpiece.fixed = {"bottom"};
  with_viscosity_and_artificial_stress(c);
  const contact::PenaltyParameters k =
      contact::default_penalty_parameters(test_p_wave_modulus, spacing, 0.35);
  GrainRun run = diving_sphere(c, 4 * spacing, 0.05 * wave_speed(), 0.5, k);
  run.solver->initialise();
  std::vector<double> history;
  for (int s = 0; s < 80; ++s) {
    run.solver->step();
    const Vec3 f = run.grain->force_on_grain();
    history.insert(history.end(), {f.x, f.y, f.z, run.grain->contact_work()});
  }
  *last_force = norm(run.grain->force_on_grain());
  return history;
}

// The grain force is summed serially in particle order: 1 and 2 threads give the same bits.
std::vector<Check> threads_grain_force(bool /*quick*/) {
  const int saved = omp_get_max_threads();
  double last_one = 0.0, last_two = 0.0;
  const std::vector<double> one = grain_history_with_threads(1, &last_one);
  const std::vector<double> two = grain_history_with_threads(2, &last_two);
  omp_set_num_threads(saved);
  return {above("|F| on the grain at the last step (the grain is in contact)", last_one, 0.0, "N"),
          within("values differing in any byte (F and W of 80 steps)",
                 static_cast<double>(count_differing(one, two)), 0.0, 0.0, "",
                 fmt::format("{} values compared", one.size()))};
}

const bool registered = register_problems({
    {"hertz", 100, "Hertz indentation of an elastic block by a rigid sphere", &hertz_indentation},
    {"coulomb", 110, "Coulomb ratio F_t/F_n = mu of a sliding sphere", &coulomb_ratio},
    {"momentum_grain", 120, "Grain impulse + workpiece momentum = supports' impulse", &momentum_with_grain},
    {"energy_grain", 130, "Frictionless contact: the grain's work = K + U + springs", &energy_with_grain},
    {"threads_grain", 140, "1 vs 2 threads: the same grain force and work at every step",
     &threads_grain_force},
});

}  // namespace
}  // namespace scribesph::verify
