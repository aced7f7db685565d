// The grain's contact as an external force (contact/grain_contact), against closed-form answers:
//  - by hand: the force on the grain is minus the sum of the particles' penalty forces, the work is
//    the trapezoidal integral of -F . v, eroded particles are skipped, a restored state gives back
//    its forces;
//  - with the SPH solver: Hertz indentation of an elastic block by a rigid sphere, the Coulomb ratio
//    of a sliding sphere, the momentum balance to round-off, the energy balance without friction and
//    viscosity, and the same grain force for 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "contact/contact_fixture.hpp"
#include "contact/grain_contact.hpp"
#include "geometry/stl.hpp"
#include "setup/tool.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::contact;
namespace t = scribesph::testing;

// A handful of free particles (unit mass and density) at the given positions.
sph::Particles loose_particles(const std::vector<Vec3>& positions) {
  sph::Particles p;
  p.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    p.position[i] = positions[i];
    p.mass[i] = 1.0;
    p.density[i] = 1.0;
  }
  return p;
}

PenaltyParameters stiffness(double k, double friction = 0.0) {
  PenaltyParameters pp;
  pp.normal_stiffness = k;
  pp.tangential_stiffness = k;
  pp.friction = friction;
  return pp;
}

// A sphere of radius 1 with its centre at (0, 0, 1) at t = 0 (reference point, the lowest point,
// at the origin), moving with v.
GrainContact unit_sphere(const Vec3& v, std::size_t n, const PenaltyParameters& k) {
  return GrainContact(RigidSurface::sphere({0, 0, 0}, 1.0), {0, 0, -1.0}, {{0, 0, 0}, v}, k, n);
}

TEST(GrainContact, ForceOnGrainIsMinusTheSumOfTheParticleForces) {
  // Particles at distance r from the centre (0, 0, 1) penetrate 1 - r along the radius.
  const std::vector<Vec3> x{{0, 0, 0.9}, {0.3, 0, 0.6}, {0, -0.4, 1.2}, {2, 0, 1}, {0, 0, -0.5}};
  sph::Particles p = loose_particles(x);
  const double k = 100.0;
  GrainContact g = unit_sphere({0, 0, 0}, p.size(), stiffness(k));
  std::vector<Vec3> f(p.size());
  g.advance_to(0.0);
  g.evaluate(p, 0.0, 0.0, f);
  Vec3 sum;
  double energy = 0.0, deepest = 0.0;
  std::size_t contacts = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 r = x[i] - Vec3{0, 0, 1};
    const double depth = 1.0 - norm(r);
    const Vec3 expected = depth > 0 ? k * depth * normalized(r) : Vec3{};
    EXPECT_NEAR(norm(f[i] - expected), 0.0, 1e-12) << i;
    sum += expected;
    if (depth > 0) {
      energy += 0.5 * k * depth * depth;
      deepest = std::max(deepest, depth);
      ++contacts;
    }
  }
  EXPECT_EQ(g.contacts(), 3u);
  EXPECT_EQ(contacts, 3u);
  EXPECT_NEAR(norm(g.force_on_grain() + sum), 0.0, 1e-12);
  EXPECT_NEAR(g.max_penetration(), deepest, 1e-15);
  EXPECT_NEAR(g.spring_energy(), energy, 1e-12);
  // evaluate adds to what the force array holds.
  g.evaluate(p, 0.0, 0.0, f);
  EXPECT_NEAR(norm(f[0] - 2.0 * k * 0.9 * Vec3{0, 0, -1}), 0.0, 1e-12);
}

TEST(GrainContact, WorkIsTheTrapezoidalIntegralOfMinusForceDotVelocity) {
  // One particle at z = -0.05 under a sphere coming down at v: from t = 0.05/v it penetrates
  // delta = v t - 0.05, the grain is pushed up with k delta, and the grain does the work
  // W = integral of k delta v dt on the workpiece (trapezoidal between evaluations).
  sph::Particles p = loose_particles({{0.0, 0.0, -0.05}});
  const double k = 10.0, v = 1.0, dt = 0.01;
  GrainContact g = unit_sphere({0, 0, -v}, 1, stiffness(k));
  std::vector<Vec3> f(1);
  double work = 0.0, previous = 0.0;
  for (int s = 0; s <= 20; ++s) {
    const double time = s * dt;
    g.advance_to(time);
    g.evaluate(p, time, s == 0 ? 0.0 : dt, f);
    const double up = k * std::max(0.0, v * time - 0.05);  // force on the grain along +z
    EXPECT_NEAR(g.force_on_grain().z, up, 1e-12) << s;
    work += 0.5 * dt * (previous + up) * v * (s > 0 ? 1.0 : 0.0);
    previous = up;
  }
  EXPECT_NEAR(g.contact_work(), work, 1e-15);
  EXPECT_NEAR(work, 0.5 * k * v * v * 0.15 * 0.15, 1e-12);  // exact for a linear ramp from t = 0.05
}

// A grain at rest whose bottom is the plane z = 0 (a large flat-bottomed tetrahedron above it).
GrainContact flat_bottomed_grain(std::size_t n, const PenaltyParameters& k) {
  geometry::TriangleMesh m;
  m.vertices = {{-10, -10, 0}, {10, -10, 0}, {0, 10, 0}, {0, 0, 5}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  return GrainContact(RigidSurface::convex(m), {0, 0, 0}, {{0, 0, 0}, {0, 0, 0}}, k, n);
}

// One particle, moved by hand, pressed a depth delta into the flat bottom of a grain at rest and
// then slid along it at u (the velocities are those of its path, so every force does the work its
// motion implies). The interface first stores k delta^2 / 2 in the normal spring, then sticks until
// the tangential spring holds mu F_n (for t_s = mu F_n / (k_t u)), then slips: Coulomb dissipates
// mu F_n u per second. So after a slide of duration T the friction heat is mu F_n u (T - t_s), and
// the grain's work W = 0 (it does not move) is the particle's work -(K + I + spring + heat) on it.
struct SlideResult {
  double heat, spring, interface_work, expected_heat, expected_spring;
};
SlideResult slide(double mu, bool back_out) {
  sph::Particles p = loose_particles({{0.0, 0.0, -0.05}});
  const double k = 100.0, delta = 0.02, w = 0.1, u = 0.5, dt = 1e-3;
  const int press = static_cast<int>(std::lround((0.05 + delta) / (w * dt))), sliding = 2000;
  GrainContact g = flat_bottomed_grain(1, stiffness(k, mu));
  std::vector<Vec3> f(1);
  double time = 0.0;
  auto move = [&](const Vec3& v, int steps) {
    for (int s = 0; s < steps; ++s) {
      p.velocity[0] = v;
      p.position[0] += v * dt;
      time += dt;
      g.evaluate(p, time, dt, f);
    }
  };
  g.evaluate(p, 0.0, 0.0, f);
  move({0, 0, w}, press);
  move({-u, 0, 0}, sliding);
  if (back_out) move({0, 0, -w}, press);
  const double fn = k * delta, slide_time = sliding * dt, stick = mu * fn / (k * u);
  SlideResult r{g.friction_heat(), g.spring_energy(), g.contact_state().interface_work,
                mu * fn * u * (slide_time - stick), 0.5 * k * delta * delta + 0.5 * (mu * fn) * (mu * fn) / k};
  if (back_out) r.expected_spring = 0.0;
  return r;
}

TEST(GrainContact, FrictionHeatIsCoulombSlipWork) {
  const SlideResult r = slide(0.3, false);
  std::printf("Sliding: friction heat %.6g J (Coulomb: %.6g J), springs %.6g J (%.6g J)\n", r.heat,
              r.expected_heat, r.spring, r.expected_spring);
  EXPECT_NEAR(r.heat / r.expected_heat, 1.0, 1e-3);
  EXPECT_NEAR(r.spring / r.expected_spring, 1.0, 1e-6);
  EXPECT_NEAR(r.interface_work, r.heat + r.spring, 1e-15);
}

TEST(GrainContact, FrictionlessInterfaceDissipatesNothing) {
  // Without friction the normal spring gives back on the way out what it took on the way in: no heat
  // beyond the trapezoid's error at the steps where the contact opens and closes (which it is,
  // relative to the energy the spring held).
  const SlideResult r = slide(0.0, true);
  const double held = 0.5 * 100.0 * 0.02 * 0.02;
  std::printf("Frictionless pass: heat %.3g J, springs %.3g J, against %.3g J held\n", r.heat, r.spring, held);
  EXPECT_EQ(r.spring, 0.0);
  EXPECT_LT(std::abs(r.heat), 1e-3 * held);
  // With friction the same path leaves heat, and the tangential spring's store is given up as heat
  // when the contact opens (nothing stays in the interface).
  const SlideResult rough = slide(0.3, true);
  EXPECT_EQ(rough.spring, 0.0);
  EXPECT_NEAR(rough.heat / (rough.expected_heat + 0.5 * (0.3 * 2.0) * (0.3 * 2.0) / 100.0), 1.0, 2e-3);
}

TEST(GrainContact, ErodedParticlesAreSkipped) {
  sph::Particles p = loose_particles({{0, 0, 0.5}, {0, 0, 0.6}});
  p.flags[1] |= sph::flag_eroded;
  GrainContact g = unit_sphere({0, 0, 0}, 2, stiffness(1.0));
  std::vector<Vec3> f(2);
  g.evaluate(p, 0.0, 0.0, f);
  EXPECT_EQ(g.contacts(), 1u);
  EXPECT_EQ(f[1], (Vec3{}));
  EXPECT_NEAR(g.force_on_grain().z, 0.5, 1e-15);
}

TEST(GrainContact, RestoredStateGivesBackItsForcesAndHistory) {
  // A particle sliding under a sphere with friction builds a tangential history.
  sph::Particles p = loose_particles({{0, 0, 0.2}});
  p.velocity[0] = {1.0, 0.0, 0.0};
  GrainContact g = unit_sphere({0, 0, 0}, 1, stiffness(50.0, 0.3));
  std::vector<Vec3> f(1);
  for (int s = 0; s < 3; ++s) g.evaluate(p, 1e-3 * s, s == 0 ? 0.0 : 1e-3, f);
  const GrainContactState saved = g.contact_state();
  EXPECT_GT(norm(saved.tangential_history[0]), 0.0);

  GrainContact h = unit_sphere({0, 0, 0}, 1, stiffness(50.0, 0.3));
  h.restore(saved);
  std::vector<Vec3> f2(1);
  h.evaluate(p, saved.last_time, 0.0, f2);  // Solver::initialise after a restart
  EXPECT_EQ(f2[0], saved.particle_force[0]);
  EXPECT_EQ(h.contact_work(), saved.contact_work);
  EXPECT_EQ(h.contact_state().tangential_history[0], saved.tangential_history[0]);
  // The next steps match the original's bit for bit.
  g.evaluate(p, 3e-3, 1e-3, f);
  h.evaluate(p, 3e-3, 1e-3, f2);
  EXPECT_EQ(g.force_on_grain(), h.force_on_grain());
  EXPECT_EQ(g.contact_work(), h.contact_work());

  GrainContactState wrong = saved;
  wrong.tangential_history.resize(2);
  EXPECT_THROW(h.restore(wrong), std::invalid_argument);
}

// --- with the SPH solver, on the elastic test material (E = 200 GPa, nu = 0.25) ---

constexpr double spacing = 1e-6;
const double wave_speed = std::sqrt(t::test_p_wave_modulus / t::test_density);  // P-wave, 9.13 km/s

// Hertz (1882): a rigid sphere of radius R pressed a depth d into an elastic half-space carries
// F = 4/3 E* sqrt(R) d^1.5 with E* = E/(1 - nu^2), over a contact radius a = sqrt(R d).
// The sphere (analytic surface, R = 12 spacings) comes down at 2 % of the P-wave speed (slow enough:
// 1 % gives forces within 2.5 %, docs/verification.md) onto a 21 x 21 x 20 block with its
// bottom fixed; d is counted from the top particle layer (z = -s/2), where the particle centres
// first touch it. Checked where the contact radius is 4 to 5 spacings (a/R = 0.33-0.42, where Hertz's
// paraboloid is within 2 % of the exact sphere of Sneddon). The block is only about 4a deep, and a
// fixed bottom stiffens a layer (+20-26 % here for an infinite layer bonded to a rigid base), while
// the free sides and the penalty layer soften it; docs/verification.md ("Hertz contact") separates
// these with a resolution study and a nearly hard contact.
TEST(GrainContactSolver, HertzIndentationOfAnElasticBlock) {
  const int nxy = 21, nz = 20;
  setup::Case c = t::block_case(nxy, nxy, nz, spacing);
  c.workpiece.fixed = {"bottom"};
  t::with_viscosity_and_artificial_stress(c);
  const double radius = 12 * spacing, speed = 0.02 * wave_speed;
  const PenaltyParameters k = default_penalty_parameters(t::test_p_wave_modulus, spacing, 0.0);
  auto run = t::make_sphere_run(c, radius, {0.5 * nxy * spacing, 0.0, -0.5 * spacing}, {0, 0, -speed}, k);
  run.solver->initialise();
  const double estar = t::test_youngs / (1.0 - t::test_poisson * t::test_poisson);
  std::vector<double> checks{4.0, 4.5, 5.0};  // a / s
  std::size_t next = 0;
  while (next < checks.size()) {
    run.solver->step();
    const double d = speed * run.solver->time();
    const double a = std::sqrt(radius * d) / spacing;
    if (a < checks[next]) continue;
    const double hertz = 4.0 / 3.0 * estar * std::sqrt(radius) * std::pow(d, 1.5);
    const double f = run.grain->force_on_grain().z;
    EXPECT_NEAR(f / hertz, 1.0, 0.15) << "a = " << a << " spacings, d = " << d / spacing << " spacings";
    std::printf("Hertz: a = %.2f s, d = %.3f s, F = %.4g N, F/F_Hertz = %.4f, max penetration %.3f s\n", a,
                d / spacing, f, f / hertz, run.grain->max_penetration() / spacing);
    ++next;
  }
}

// A sphere of R = 12 spacings diving along x at slope `slope` (depth grows by `slope` per unit of
// travel) into an nx x ny x nz block from its top particle layer at x = x0.
t::GrainRun diving_sphere(const setup::Case& c, double x0, double speed, double slope,
                          const PenaltyParameters& k) {
  const Vec3 velocity = speed / std::sqrt(1.0 + slope * slope) * Vec3{1.0, 0.0, -slope};
  return t::make_sphere_run(c, 12 * spacing, {x0, 0.0, -0.5 * spacing}, velocity, k);
}

// Coulomb: once every contact slips, each particle's tangential force is mu times its normal force
// against the sliding, so a shallow sphere sliding over an elastic block feels F_t / F_n = mu (the
// normals' horizontal components cancel over a Hertzian patch: no ploughing in elasticity).
TEST(GrainContactSolver, SlidingSphereFeelsCoulombRatio) {
  setup::Case c = t::block_case(24, 14, 10, spacing);
  c.workpiece.fixed = {"bottom"};
  t::with_viscosity_and_artificial_stress(c);
  const double mu = 0.35, slope = 0.1, speed = 0.05 * wave_speed;
  const PenaltyParameters k = default_penalty_parameters(t::test_p_wave_modulus, spacing, mu);
  auto run = diving_sphere(c, 6 * spacing, speed, slope, k);
  run.solver->initialise();
  const double travel = 10 * spacing;  // to a depth of 1 spacing, a = 3.5 spacings
  double ratio_sum = 0.0;
  int samples = 0;
  while (speed * run.solver->time() < travel) {
    run.solver->step();
    if (speed * run.solver->time() < 0.75 * travel) continue;  // the last quarter: developed sliding
    const Vec3 f = run.grain->force_on_grain();
    ratio_sum += -f.x / f.z;
    ++samples;
  }
  ASSERT_GT(samples, 10);
  const double ratio = ratio_sum / samples;
  std::printf("Friction: F_t/F_n = %.4f over the last quarter (mu = %.2f), F_n = %.4g N\n", ratio, mu,
              run.grain->force_on_grain().z);
  EXPECT_NEAR(ratio / mu, 1.0, 0.05);
}

// Newton's third law through the integrator: the impulse the grain receives, the trapezoidal sum of
// its force with the solver's step sizes (what the leapfrog's half kicks deliver), plus the change of
// the workpiece's momentum, equals the impulse of the supports on the fixed particles, to round-off.
TEST(GrainContactSolver, GrainImpulseBalancesWorkpieceMomentumAndSupports) {
  setup::Case c = t::block_case(20, 12, 8, spacing);
  c.workpiece.fixed = {"bottom", "back", "left", "right"};
  t::with_viscosity_and_artificial_stress(c);
  const PenaltyParameters k = default_penalty_parameters(t::test_p_wave_modulus, spacing, 0.35);
  // Entering through the front face so that fixed side particles are touched as well.
  auto run = t::make_sphere_run(c, 6 * spacing, {-6 * spacing, 5.5 * spacing, -2.5 * spacing},
                                {0.05 * wave_speed, 0.0, -0.005 * wave_speed}, k);
  run.solver->initialise();
  const Vec3 p0 = run.solver->energy_momentum().momentum;
  Vec3 impulse;
  double scale = 0.0;
  bool touched_fixed = false;
  // Until 12 ns: the grain (at 450 m/s, through the front face) then drives the side particles into
  // the fixed ones, which cannot give way, and the run blows up at 15-17 ns at any CFL number.
  while (run.solver->time() < 12e-9) {
    const Vec3 before = run.grain->force_on_grain();
    const double dt = run.solver->dt();
    run.solver->step();
    const Vec3 after = run.grain->force_on_grain();
    impulse += 0.5 * dt * (before + after);
    scale += 0.5 * dt * (norm(before) + norm(after));
    const auto& st = run.grain->contact_state();
    for (std::size_t i = 0; i < st.particle_force.size() && !touched_fixed; ++i)
      touched_fixed = run.workpiece.particles.is_fixed(i) && norm(st.particle_force[i]) > 0.0;
    ASSERT_FALSE(run.solver->check_health().has_value()) << "step " << run.solver->steps();
  }
  const Vec3 dp = run.solver->energy_momentum().momentum - p0;
  const Vec3 reaction = run.solver->fixed_reaction_impulse();
  const double residual = norm(impulse + dp - reaction);
  std::printf(
      "Momentum: |I_grain| = %.4g N s, |dp| = %.4g, |I_supports| = %.4g, residual %.3g (relative %.3g)\n",
      norm(impulse), norm(dp), norm(reaction), residual, residual / scale);
  EXPECT_GT(scale, 0.0);
  EXPECT_TRUE(touched_fixed);
  EXPECT_LT(residual, 1e-10 * scale);
}

// Without friction and without artificial viscosity nothing dissipates: the work the grain does
// goes into kinetic and internal energy and the penalty springs, W = K + U + E_springs.
TEST(GrainContactSolver, FrictionlessContactConservesEnergy) {
  const int nxy = 15, nz = 10;
  setup::Case c = t::block_case(nxy, nxy, nz, spacing);  // no viscosity, no artificial stress
  c.workpiece.fixed = {"bottom"};
  const double radius = 8 * spacing, speed = 0.02 * wave_speed;
  const PenaltyParameters k = default_penalty_parameters(t::test_p_wave_modulus, spacing, 0.0);
  auto run = t::make_sphere_run(c, radius, {0.5 * nxy * spacing, 0.0, -0.5 * spacing}, {0, 0, -speed}, k);
  run.solver->initialise();
  double worst = 0.0, worst_without_springs = 0.0;
  while (speed * run.solver->time() < 1.5 * spacing) {
    run.solver->step();
    const sph::EnergyMomentum e = run.solver->energy_momentum();
    const double w = run.grain->contact_work();
    if (speed * run.solver->time() < 0.5 * spacing) continue;  // relative to a work that has built up
    worst = std::max(worst, std::abs(e.total_kinetic() + e.total_internal() + run.grain->spring_energy() - w) / w);
    worst_without_springs = std::max(worst_without_springs, std::abs(e.total_kinetic() + e.total_internal() - w) / w);
  }
  std::printf("Energy: |K + U + E_springs - W| / W <= %.4f; without the springs' energy %.4f\n", worst,
              worst_without_springs);
  EXPECT_LT(worst, 0.03);
}

// The grain force is summed serially in particle order: 1 and 2 threads give the same bits.
TEST(GrainContactSolver, GrainForceIsTheSameForOneAndTwoThreads) {
  auto history = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    setup::Case c = t::block_case(12, 8, 6, spacing);
    c.workpiece.fixed = {"bottom"};
    t::with_viscosity_and_artificial_stress(c);
    const PenaltyParameters k = default_penalty_parameters(t::test_p_wave_modulus, spacing, 0.35);
    auto run = diving_sphere(c, 4 * spacing, 0.05 * wave_speed, 0.5, k);
    run.solver->initialise();
    std::vector<Vec3> forces;
    std::vector<double> work;
    for (int s = 0; s < 80; ++s) {
      run.solver->step();
      forces.push_back(run.grain->force_on_grain());
      work.push_back(run.grain->contact_work());
    }
    omp_set_num_threads(saved);
    return std::pair{forces, work};
  };
  const auto one = history(1), two = history(2);
  ASSERT_EQ(one.first.size(), two.first.size());
  EXPECT_GT(norm(one.first.back()), 0.0);
  for (std::size_t s = 0; s < one.first.size(); ++s) {
    ASSERT_EQ(one.first[s].x, two.first[s].x) << "step " << s;
    ASSERT_EQ(one.first[s].y, two.first[s].y) << "step " << s;
    ASSERT_EQ(one.first[s].z, two.first[s].z) << "step " << s;
    ASSERT_EQ(one.second[s], two.second[s]) << "step " << s;
  }
}

// A small scribing case through the whole set-up path (case -> workpiece -> build_tool -> solver):
// the paper's 40 m/s tetra grain in a coarse SiC-matrix (JH-2) block, 2 um spacing. The cutting
// face's section below the surface grows with the depth of cut, so the peak normal force must grow
// with it (the paper: about linearly). At this resolution 3 and 6 um engage one and three particle
// rows; the measured growth, F_n(6 um)/F_n(3 um) = 1.77 (d_c^0.82), is recorded in docs/contact.md.
// The test asserts a clear growth (more than 20 %), not a power, which this coarse a case cannot
// resolve.
setup::Case scribing_case(double depth_of_cut) {
  setup::Case c;
  c.source = "<scribing test>";
  c.workpiece.size = {30e-6, 20e-6, 14e-6};
  c.workpiece.spacing = 2e-6;
  c.workpiece.material = "matrix";
  c.workpiece.fixed = {"bottom", "back", "left", "right", "front_lower_half"};
  c.materials = {{"matrix", "jh2", "sic_matrix", {}}};
  setup::ToolSettings tool;
  tool.shape = setup::ToolShape::tetra;
  tool.preset = "paper_40ms";
  tool.depth_of_cut = depth_of_cut;
  tool.start_gap = 1e-6;
  tool.speed = 100.0;  // five times the paper's, to keep the test short (still 1 % of the sound speed)
  tool.friction = 0.35;
  c.tool = tool;
  return c;
}

double scribing_peak_normal_force(double depth_of_cut) {
  setup::Case c = scribing_case(depth_of_cut);
  const setup::ToolSettings& tool = *c.tool;
  setup::Workpiece w = setup::build_workpiece(c);
  setup::Tool grain = setup::build_tool(c, w);
  sph::Solver solver(w.particles, std::move(w.materials), w.solver, grain.contact.get());
  solver.initialise();
  const double end = (grain.travel_to_block + 14e-6) / tool.speed;
  double peak = 0.0;
  while (solver.time() < end) {
    solver.step();
    peak = std::max(peak, grain.contact->force_on_grain().z);
  }
  return peak;
}

// The energy accounts of a scribing run close: the grain's work goes into the workpiece's kinetic and
// internal energy, the penalty springs, friction heat and what eroded particles carry away, so
// K + I + springs + heat - W (eroded particles' K and I included) stays at its initial value to
// within 1 % of W, in both failure modes. The same case as above, 6 um deep.
double scribing_energy_drift(setup::FailureMode failure, double* heat_share) {
  setup::Case c = scribing_case(6e-6);
  c.solver.failure = failure;
  setup::Workpiece w = setup::build_workpiece(c);
  setup::Tool grain = setup::build_tool(c, w);
  sph::Solver solver(w.particles, std::move(w.materials), w.solver, grain.contact.get());
  solver.initialise();
  auto total = [&] {
    const sph::EnergyMomentum e = solver.energy_momentum();
    return e.total_kinetic() + e.total_internal() + grain.contact->spring_energy() + grain.contact->friction_heat() -
           grain.contact->contact_work();
  };
  const double e0 = total();
  const double end = (grain.travel_to_block + 14e-6) / c.tool->speed;
  double drift = 0.0;
  while (solver.time() < end) {
    solver.step();
    drift = std::max(drift, std::abs(total() - e0));
  }
  const double work = grain.contact->contact_work();
  *heat_share = grain.contact->friction_heat() / work;
  return drift / work;
}

TEST(GrainScribing, EnergyAccountsCloseForBothFailureModes) {
  for (const setup::FailureMode mode : {setup::FailureMode::erode, setup::FailureMode::fluid}) {
    double heat_share = 0.0;
    const double drift = scribing_energy_drift(mode, &heat_share);
    std::printf("Scribing energy (%s): max |total - total(0)| / W = %.2e, friction heat %.3f W\n",
                mode == setup::FailureMode::erode ? "erode" : "fluid", drift, heat_share);
    EXPECT_LT(drift, 0.01);
    EXPECT_GT(heat_share, 0.05);  // friction 0.35: heat is a sizeable part of the work
  }
}

TEST(GrainScribing, PeakNormalForceGrowsWithDepthOfCut) {
  const double shallow = scribing_peak_normal_force(3e-6), deep = scribing_peak_normal_force(6e-6);
  std::printf("Scribing: peak F_n = %.4g N at 3 um, %.4g N at 6 um (ratio %.3f)\n", shallow, deep,
              deep / shallow);
  EXPECT_GT(shallow, 0.0);
  EXPECT_GT(deep / shallow, 1.2);
}

}  // namespace
