// Verification problems of the SPH solid solver (sph::Solver on the elastic test material of
// verify/blocks.hpp, E = 200 GPa, ν = 0.25, ρ = 3000 kg/m³, Δp = 1 µm): closed-form answers, or an
// independent computation (a replay of the material model), and conservation to round-off.
// docs/verify.md and docs/verification.md have the studies behind each set-up and tolerance.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "material/registry.hpp"
#include "sph/velocity_gradient.hpp"
#include "verify/blocks.hpp"
#include "verify/problems.hpp"

namespace scribesph::verify {
namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();

// A linear velocity field v = A x + b with a full (non-symmetric) A on a 7 × 6 × 5 block: the
// corrected gradient (Randles & Libersky 1996) is exact for it at every particle, surface and corner
// particles included, to round-off (1e-10 of A's entries, which are of order 1 in 1/µs).
std::vector<Check> patch_test(bool /*quick*/) {
  Run run = make_run(block_case(7, 6, 5));
  sph::Particles& p = run.workpiece.particles;
  const Mat3 a{{{{0.3, -1.2, 0.7}, {2.1, -0.4, 0.9}, {-0.8, 1.5, 0.25}}}};
  const Vec3 b{4.0, -2.0, 1.0};
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = a * (p.position[i] * 1e6) + b;
  run.solver->initialise();  // builds the neighbour lists
  std::vector<double> volume(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) volume[i] = p.mass[i] / p.density[i];
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Mat3 l = sph::velocity_gradient(p, run.solver->neighbours().of(i), volume, run.solver->kernel(), i);
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) {
        const double error = std::fabs(l(r, s) * 1e-6 - a(r, s));
        worst = std::isnan(error) ? error : std::max(worst, error);
      }
  }
  return {within("largest |L - A| over particles and components", worst, 0.0, 1e-10, "1/us",
                 fmt::format("{} particles", p.size()))};
}

// Longitudinal (P-wave) speed c_L = sqrt((K + 4G/3)/ρ). Two halves of a 60 × 20 × 20 block move
// towards each other at ±1 m/s: from the mid-plane a compression front runs into each half at c_L,
// bringing the particles to rest behind it. Two probes on the axis, 5 and 25 spacings from the plane,
// time the front's arrival where the velocity has made a quarter of its jump: the discrete front
// broadens as it runs and the lateral release from the free sides lowers the plateau behind it, so
// the half-jump point lags (about −7 % on this section) while the first motion leads (+4 %, the
// kernel's reach); the quarter-jump onset is within 2 % (tolerance 3 %).
std::vector<Check> p_wave_speed(bool /*quick*/) {
  const double dp = 1e-6;
  setup::Case c = block_case(60, 20, 20, dp);
  c.solver.viscosity_alpha = 0.5;  // damps the ringing behind the front; its speed is unaffected
  c.solver.viscosity_beta = 0.0;
  c.workpiece.velocity_regions = {{{0, -10 * dp, -20 * dp}, {30 * dp, 10 * dp, 0}, {1.0, 0, 0}},
                                  {{30 * dp, -10 * dp, -20 * dp}, {60 * dp, 10 * dp, 0}, {-1.0, 0, 0}}};
  Run run = make_run(c);
  const sph::Particles& p = run.workpiece.particles;
  const std::size_t a = sph::nearest_particle(p, {35.5 * dp, 0.5 * dp, -9.5 * dp});
  const std::size_t b = sph::nearest_particle(p, {55.5 * dp, 0.5 * dp, -9.5 * dp});
  const double c_l = std::sqrt((test_bulk + 4.0 * test_shear / 3.0) / test_density);
  run.solver->initialise();
  double ta = -1, tb = -1, prev_t = 0, prev_va = -1, prev_vb = -1;
  const double level = -0.75;
  while (tb < 0 && run.solver->time() < 60 * dp / c_l) {
    run.solver->step();
    const double now = run.solver->time(), va = p.velocity[a].x, vb = p.velocity[b].x;
    if (ta < 0 && va >= level) ta = prev_t + (now - prev_t) * (level - prev_va) / (va - prev_va);
    if (tb < 0 && vb >= level) tb = prev_t + (now - prev_t) * (level - prev_vb) / (vb - prev_vb);
    prev_t = now;
    prev_va = va;
    prev_vb = vb;
  }
  if (!(ta > 0 && tb > ta)) {
    return {
        within("c / c_L", not_measured, 1.0, 0.03, "",
               fmt::format("the front did not reach both probes in order (t_a = {:.4g} s, t_b = {:.4g} s)",
                           ta, tb))};
  }
  const double measured = (p.position[b].x - p.position[a].x) / (tb - ta);
  return {within("c / c_L", measured / c_l, 1.0, 0.03, "",
                 fmt::format("c = {:.1f} m/s, c_L = {:.1f} m/s", measured, c_l))};
}

// The clamped-free first mode φ(s) at s = β1 (x − x0), and c1 = ∫φ'² ds / ∫φ² ds over [0, β1 L]
// (midpoint rule): the factor of the first-order Timoshenko correction (1.3219).
constexpr double beta1_l = 1.87510407;
double clamped_free_sigma() {
  return (std::cos(beta1_l) + std::cosh(beta1_l)) / (std::sin(beta1_l) + std::sinh(beta1_l));
}
double clamped_free_mode(double s) {
  const double sigma = clamped_free_sigma();
  return (std::cos(s) - std::cosh(s)) - sigma * (std::sin(s) - std::sinh(s));
}
double clamped_free_c1() {
  const double sigma = clamped_free_sigma();
  double phi2 = 0.0, dphi2 = 0.0;
  for (int q = 0; q < 4000; ++q) {
    const double s = beta1_l * (q + 0.5) / 4000.0;
    const double phi = clamped_free_mode(s);
    const double dphi = (-std::sin(s) - std::sinh(s)) - sigma * (std::cos(s) - std::cosh(s));
    phi2 += phi * phi;
    dphi2 += dphi * dphi;
  }
  return dphi2 / phi2;
}

struct BeamPeriod {
  double measured = not_measured;  // s, the second zero crossing of the tip's mean displacement
  double theory = 0.0;             // s
  std::size_t particles = 0;
  std::uint64_t steps = 0;
};

// A beam of free length nl Δp, thickness nh Δp and width 3 Δp, clamped by 4 layers of fixed
// particles, given the Euler–Bernoulli first-mode velocity profile (tip 0.5 m/s: linear amplitude).
BeamPeriod cantilever(int nh, int nl) {
  const double dp = 1e-6;
  const int root = 4, nw = 3;
  Run run = make_run(block_case(root + nl, nw, nh, dp));
  sph::Particles& p = run.workpiece.particles;
  const double length = nl * dp, x0 = root * dp, thickness = nh * dp;
  const double k = beta1_l / length;
  const double v0 = 0.5, tip_mode = clamped_free_mode(beta1_l);
  double tip_x = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.position[i].x < x0) {
      p.flags[i] |= sph::flag_fixed;
      continue;
    }
    p.velocity[i] = {0, 0, v0 * clamped_free_mode(k * (p.position[i].x - x0)) / tip_mode};
    tip_x = std::max(tip_x, p.position[i].x);
  }
  std::vector<std::size_t> tip;
  std::vector<double> z0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.position[i].x > tip_x - 0.5 * dp) {
      tip.push_back(i);
      z0.push_back(p.position[i].z);
    }
  }
  auto tip_displacement = [&] {
    double s = 0.0;
    for (std::size_t j = 0; j < tip.size(); ++j) s += p.position[tip[j]].z - z0[j];
    return s / static_cast<double>(tip.size());
  };
  const double e = test_youngs, nu = test_poisson;
  const double omega_eb =
      beta1_l * beta1_l / (length * length) * std::sqrt(e * thickness * thickness / 12.0 / test_density);
  const double kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  const double r2_l2 = thickness * thickness / 12.0 / (length * length);
  const double omega = omega_eb * (1.0 - 0.5 * clamped_free_c1() * beta1_l * beta1_l * r2_l2 *
                                             (1.0 + e / (kappa * test_shear)));
  BeamPeriod out;
  out.theory = 2.0 * pi / omega;
  out.particles = p.size();
  run.solver->initialise();
  std::vector<double> crossings;
  double prev_u = 1e-30, prev_t = 0.0;
  while (crossings.size() < 2 && run.solver->time() < 1.5 * out.theory) {
    run.solver->step();
    const double u = tip_displacement(), now = run.solver->time();
    if ((u < 0) != (prev_u < 0)) crossings.push_back(prev_t + (now - prev_t) * prev_u / (prev_u - u));
    prev_u = u;
    prev_t = now;
  }
  if (crossings.size() == 2) out.measured = crossings[1];
  out.steps = run.solver->steps();
  return out;
}

// First bending mode of a cantilever (Gray, Monaghan & Swift 2001 style), L/H = 5. Theory:
// Euler–Bernoulli ω_EB = (β1 L)² sqrt(E I/(ρ A L⁴)), β1 L = 1.8751, I/A = H²/12, with the beam
// modulus E (width under a fifth of the thickness: plane stress across it), and Timoshenko's shear and
// rotary inertia to first order, ω_T/ω_EB ≈ 1 − ½ c1 (β1 r)² (1 + E/(κG)), r² = H²/12,
// κ = 10(1+ν)/(12+11ν), c1 = 1.3219 for the clamped-free mode (0.9694 at L/H = 5; the root of
// Timoshenko's frequency equation is 0.9710). No artificial stress: it softens the tensile side at
// every resolution, and at strains ~1e-4 there is no tensile instability within the period.
// The SPH period is long and converges to theory (docs/verification.md): the free surfaces' one-sided
// gradients (≈ 3.5/N² in period) and the fixed particles' clamp acting ~0.8 Δp inside its face
// (≈ 1.7 Δp/L). Full: N = 16 through the thickness, 3.3 % above this formula, tolerance 5 %.
// Quick: N = 8 (an eighth of the cost), about 3.5/64 + 1.7/40 ≈ 10 % above, tolerance 12 % (the
// same margin over the expected excess as the full variant's).
std::vector<Check> cantilever_period(bool quick) {
  const int nh = quick ? 8 : 16;
  const double tolerance = quick ? 0.12 : 0.05;
  const BeamPeriod b = cantilever(nh, 5 * nh);
  const std::string how = fmt::format(
      "N = {} through the thickness, L/H = 5, {} particles, {} steps; T = {:.5g} s, "
      "theory {:.5g} s",
      nh, b.particles, b.steps, b.measured, b.theory);
  return {within("c1 of the clamped-free mode (quadrature)", clamped_free_c1(), 1.3219, 1e-4),
          within("T / T_Timoshenko", b.measured / b.theory, 1.0, tolerance, "",
                 std::isnan(b.measured) ? "no second zero crossing within 1.5 periods" : how)};
}

// JH-2 uniaxial-strain compression of an 8³ block (SiC matrix preset) to 3 % logarithmic strain in
// 300 steps at ε̇ = 1 1/s (quasi-static: R = 1; the matrix yields near σ_xx ≈ −6.6 GPa and damages),
// by prescribed motion v_x = −ε̇ (x − x_ref). The velocities are set so that the field is exactly
// linear at the positions where the solver evaluates L (after its drift): v = (I − dt A)⁻¹ A x,
// A = diag(−ε̇, 0, 0). The corrected gradient then gives d = diag(−ε̇, 0, 0), w = 0 at every particle
// and ρ = ρ0 exp(ε̇ t): each particle follows the material driver's path, whose direct replay is the
// reference. Interior particles within 2 % (the verification requirement); every particle, surfaces
// included, within 1e-9 of the stress scale (same inputs, same arithmetic, up to the round-off of L).
std::vector<Check> jh2_block_replay(bool /*quick*/) {
  const int n = 8, steps = 300;
  const double dp = 1e-6, rate = 1.0, strain = 0.03, dt = strain / rate / steps;
  setup::Case c = block_case(n, n, n, dp);
  setup::MaterialSettings m;
  m.name = "solid";
  m.model = "jh2";
  m.preset = "sic_matrix";
  c.materials = {m};
  Run run = make_run(c);
  sph::Particles& p = run.workpiece.particles;
  const double x_ref = 0.0;
  const auto model = material::make_model("jh2", "sic_matrix", {}, "replay");
  material::PointState ref = model->initial_state();
  const double rho0 = model->reference_density();

  run.solver->initialise();
  double max_stress = 0.0;
  double worst_all = 0.0, worst_interior_sxx = 0.0, worst_interior_p = 0.0, worst_interior_d = 0.0;
  for (int s = 1; s <= steps; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i)
      p.velocity[i] = {-rate * (p.position[i].x - x_ref) / (1.0 + rate * dt), 0.0, 0.0};
    run.solver->advance_prescribed(dt);

    material::PointIncrement inc;
    inc.rate_of_deformation = SymTensor3{-rate, 0, 0, 0, 0, 0};
    inc.dt = dt;
    inc.density = rho0 * std::exp(rate * dt * s);
    model->update(ref, inc);
    const SymTensor3 sr = ref.stress();
    max_stress = std::max(max_stress, std::fabs(sr.xx));

    const double ex = std::exp(-rate * dt * s);  // the x extent shrinks by this factor
    for (std::size_t i = 0; i < p.size(); ++i) {
      const SymTensor3 si = p.state[i].stress();
      const double dev =
          std::max({std::fabs(si.xx - sr.xx), std::fabs(si.yy - sr.yy), std::fabs(si.zz - sr.zz),
                    std::fabs(si.xy), std::fabs(si.yz), std::fabs(si.xz)});
      worst_all = std::max(worst_all, dev / std::max(max_stress, 1.0));
      const Vec3& x = p.position[i];
      const bool interior = x.x > 2.0 * dp * ex && x.x < (n - 2) * dp * ex &&
                            std::fabs(x.y) < (0.5 * n - 2) * dp && x.z < -2.0 * dp && x.z > -(n - 2) * dp;
      if (!interior) continue;
      if (std::fabs(sr.xx) > 0.0)
        worst_interior_sxx = std::max(worst_interior_sxx, std::fabs(si.xx / sr.xx - 1.0));
      if (std::fabs(ref.pressure) > 0.0)
        worst_interior_p = std::max(worst_interior_p, std::fabs(p.state[i].pressure / ref.pressure - 1.0));
      worst_interior_d = std::max(worst_interior_d, std::fabs(p.state[i].damage - ref.damage));
    }
  }
  const std::string final_state = fmt::format("replay at 3 %: sigma_xx {:.4g} Pa, P {:.4g} Pa, D {:.4g}",
                                              ref.stress().xx, ref.pressure, ref.damage);
  return {above("replay: damage at 3 % (the path went through damage)", ref.damage, 0.01, "", final_state),
          above("replay: plastic strain at 3 % (the path yielded)", ref.effective_plastic_strain, 0.0),
          within("density / (rho0 exp(0.03))", p.density[0] / (rho0 * std::exp(strain)), 1.0, 1e-12),
          below("interior: largest |sigma_xx / replay - 1|", worst_interior_sxx, 0.02),
          below("interior: largest |P / replay - 1|", worst_interior_p, 0.02),
          below("interior: largest |D - replay|", worst_interior_d, 0.02),
          below("all particles: largest stress deviation / stress scale", worst_all, 1e-9)};
}

// A free 8 × 7 × 6 block given a random velocity field (±5 m/s), with artificial viscosity and
// stress (both pairwise symmetric): stresses develop everywhere, and the sum of m v must not change
// beyond round-off over 200 steps (pair forces are exact negatives of each other).
std::vector<Check> momentum_free_block(bool /*quick*/) {
  const MomentumDrift d = momentum_drift(block_case(8, 7, 6));
  return {above("largest von Mises stress (the body carries internal stresses)", d.max_stress, 1e6, "Pa"),
          below("|sum m v (200 steps) - sum m v (0)| / sum m |v|", d.relative, 1e-13)};
}

// Free-free longitudinal vibration of a 24 × 4 × 4 bar, v_x = v0 cos(π x/L): without artificial
// viscosity the sum of kinetic and stored elastic energy, Σ ½ m v² + Σ V (s:s/(4G) + P²/(2K)), is a
// constant of the continuous problem; the scheme must keep it within 1 % over three periods
// T = 2L/c_bar, while the energy really goes back and forth between the two forms.
std::vector<Check> energy_free_vibration(bool /*quick*/) {
  const setup::Case c = block_case(24, 4, 4);
  Run run = make_run(c);
  const VibrationEnergy e = free_vibration_energy(run, c);
  return {below("smallest kinetic energy / E0 (energy went back and forth)", e.min_kinetic, 0.2),
          below("largest |E - E0| / E0 over three periods", e.max_deviation, 0.01)};
}

// An impulsive start (docs/stability.md, "Impulsive starts"): a 16 × 16 × 8 block at 1 µm held at its
// bottom whose top patch 6 × 6 × 3 starts at 50 m/s into it, with the default artificial viscosity
// and stress, for 10 ns. Nothing enters or leaves, so kinetic + internal energy (the viscosity's and
// the artificial stress's heat in it) stays at its start value up to the time integration's error,
// which must be second order in dt: the largest |E − E0| over the patch's energy E0 below 2 % at the
// default CFL, and at least 3 times smaller at half the step (first order gives 2; the account that
// credited the pair terms' heat once per step at the half-step velocities drifted −6.3 % and −4.2 %
// at CFL 0.55 and 0.3).
double impact_energy_error(double cfl) {
  const double dp = 1e-6;
  setup::Case c = block_case(16, 16, 8, dp);
  with_viscosity_and_artificial_stress(c);
  c.workpiece.fixed = {"bottom"};
  c.workpiece.velocity_regions = {{{5 * dp, -3 * dp, -3 * dp}, {11 * dp, 3 * dp, 0}, {0, 0, -50.0}}};
  c.solver.cfl = cfl;
  Run run = make_run(c);
  run.solver->initialise();
  auto energy = [&] {
    const sph::EnergyMomentum e = run.solver->energy_momentum();
    return e.total_kinetic() + e.total_internal();
  };
  const double e0 = energy();
  double error = 0.0;
  while (run.solver->time() < 10e-9) {
    run.solver->step();
    error = std::max(error, std::fabs(energy() - e0));
  }
  return error / e0;
}

std::vector<Check> impact_energy(bool /*quick*/) {
  const double cfl = sph::SolverSettings{}.cfl;
  const double at_default = impact_energy_error(cfl), at_half = impact_energy_error(0.5 * cfl);
  return {below("largest |E - E0| / E0 at the default CFL", at_default, 0.02, "",
                fmt::format("CFL {}", cfl)),
          above("its ratio to the same at half the CFL (second order: 4)", at_default / at_half, 3.0, "",
                fmt::format("{:.3g} at CFL {}", at_half, 0.5 * cfl))};
}

// The bytes of a state to compare across thread counts, one double at a time.
void append_state(const sph::Particles& p, std::vector<double>& out) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const material::PointState& s = p.state[i];
    const SymTensor3& d = s.deviatoric_stress;
    out.insert(out.end(), {p.position[i].x, p.position[i].y, p.position[i].z, p.velocity[i].x,
                           p.velocity[i].y, p.velocity[i].z, p.density[i], d.xx, d.yy, d.zz, d.xy, d.yz, d.xz,
                           s.pressure, s.effective_plastic_strain, s.damage, s.bulking_pressure});
  }
}

std::vector<double> free_block_state_with_threads(int threads) {
  omp_set_num_threads(threads);
  setup::Case c = block_case(10, 9, 8);
  with_viscosity_and_artificial_stress(c);
  Run run = make_run(c);
  randomise_velocities(run.workpiece.particles, 11, 20.0);
  run.solver->initialise();
  for (int s = 0; s < 50; ++s) run.solver->step();
  std::vector<double> out;
  append_state(run.workpiece.particles, out);
  return out;
}

// Every neighbour sum is a gather in a fixed order, so 1 and 2 threads give the same bits: a
// 10 × 9 × 8 block with random velocities (±20 m/s), viscosity and artificial stress, 50 steps.
std::vector<Check> threads_solver_state(bool /*quick*/) {
  const int saved = omp_get_max_threads();
  const std::vector<double> one = free_block_state_with_threads(1);
  const std::vector<double> two = free_block_state_with_threads(2);
  omp_set_num_threads(saved);
  return {within("values differing in any byte (x, v, rho, stress)",
                 static_cast<double>(count_differing(one, two)), 0.0, 0.0, "",
                 fmt::format("{} values compared", one.size()))};
}

const bool registered = register_problems({
    {"jh2_block", 20, "JH-2 block in prescribed uniaxial strain against a replay of the material model",
     &jh2_block_replay},
    {"patch", 30, "Patch test: a linear velocity field gives the exact gradient at every particle",
     &patch_test},
    {"p_wave", 40, "P-wave speed sqrt((K + 4G/3)/rho) from an impact front", &p_wave_speed},
    {"cantilever", 50, "Cantilever first-mode period against Euler-Bernoulli with Timoshenko's correction",
     &cantilever_period},
    {"momentum_free", 60, "Linear momentum of a free block with internal stresses", &momentum_free_block},
    {"energy_free", 70, "Kinetic + elastic energy of a free vibration over three periods",
     &energy_free_vibration},
    {"impact_energy", 75, "Energy account of an impulsive start: second order in dt", &impact_energy},
    {"threads_state", 80, "1 vs 2 threads: the same state after 50 steps", &threads_solver_state},
});

}  // namespace
}  // namespace scribesph::verify
