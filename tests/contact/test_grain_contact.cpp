// The grain's contact as an external force (contact/grain_contact), against closed-form answers:
//  - by hand: the force on the grain is minus the sum of the particles' penalty forces, the work is
//    the trapezoidal integral of -F . v, eroded particles are skipped, a restored state gives back
//    its forces;
//  - with the SPH solver: the energy balance without friction and viscosity (the other solver checks,
//    Hertz, Coulomb, momentum, threads, are `scribesph verify` problems: see below);
//  - a small scribing case: the energy accounts close, the force grows with the depth of cut.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "contact/grain_contact.hpp"
#include "geometry/stl.hpp"
#include "setup/build.hpp"
#include "setup/grain.hpp"
#include "sph/solver.hpp"
#include "verify/check_expectations.hpp"
#include "verify/problems.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::contact;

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
  return GrainContact(RigidSurface::sphere({0, 0, 0}, 1.0), {0, 0, -1.0}, GrainPath::straight({0, 0, 0}, v), k, n);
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
  return GrainContact(RigidSurface::convex(m), {0, 0, 0}, GrainPath::straight({0, 0, 0}, {0, 0, 0}), k, n);
}

// One particle, moved by hand, pressed a depth delta into the flat bottom of a grain at rest and
// then slid along it at u (the velocities are those of its path, so every force does the work its
// motion implies). The interface first stores k delta^2 / 2 in the normal spring, then sticks until
// the tangential spring holds mu F_n (for t_s = mu F_n / (k_t u)), then slips: Coulomb dissipates
// mu F_n u per second. So after a slide of duration T the friction heat is mu F_n u (T - t_s), and
// the grain's work W = 0 (it does not move) is the particle's work -(K + I + spring + heat) on it.
// What the particle received is summed here as the solver's kicks would (sph/kick_work.hpp): each
// evaluation's force over half the step before it and half the step after, at the path's velocity.
struct SlideResult {
  double heat, spring, work, expected_heat, expected_spring;
};
SlideResult slide(double mu, bool back_out) {
  sph::Particles p = loose_particles({{0.0, 0.0, -0.05}});
  const double k = 100.0, delta = 0.02, w = 0.1, u = 0.5, dt = 1e-3;
  const int press = static_cast<int>(std::lround((0.05 + delta) / (w * dt))), sliding = 2000;
  GrainContact g = flat_bottomed_grain(1, stiffness(k, mu));
  std::vector<Vec3> f(1);
  double time = 0.0, received = 0.0;
  auto move = [&](const Vec3& v, int steps) {
    for (int s = 0; s < steps; ++s) {
      const Vec3 previous = f[0];
      p.velocity[0] = v;
      p.position[0] += v * dt;
      time += dt;
      f[0] = Vec3{};
      g.evaluate(p, time, dt, f);
      received += 0.5 * dt * dot(previous + f[0], v);
    }
  };
  g.evaluate(p, 0.0, 0.0, f);
  move({0, 0, w}, press);
  move({-u, 0, 0}, sliding);
  if (back_out) move({0, 0, -w}, press);
  const double fn = k * delta, slide_time = sliding * dt, stick = mu * fn / (k * u);
  SlideResult r{g.friction_heat(received), g.spring_energy(), g.contact_work(),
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
  EXPECT_EQ(r.work, 0.0);  // the grain is at rest: what the particle gave up is all in the interface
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

// The end-of-cut rule asks each particle whether it can still meet the grain at the current
// velocities: beyond the grain's box (here x, y in [-1, 1], z in [0, 2], moving at 10 m/s along +x)
// by more than the clearance along an axis, with a velocity that does not close the gap.
TEST(GrainContact, NoParticleCanMeetTheGrainOnlyWhenEveryGapOpens) {
  const double clearance = 0.1;
  const GrainContact g = unit_sphere({10, 0, 0}, 1, stiffness(1.0));
  auto alone = [&](const Vec3& x, const Vec3& v) {
    sph::Particles p = loose_particles({x});
    p.velocity[0] = v;
    return g.can_meet_no_particle(p, 1, 0.0, clearance);
  };
  EXPECT_TRUE(alone({-2, 0, 1}, {0, 0, 0})) << "behind, at rest";
  EXPECT_TRUE(alone({-2, 0, 1}, {9.9, 0, 0})) << "behind, slower than the grain";
  EXPECT_FALSE(alone({-2, 0, 1}, {10.1, 0, 0})) << "behind, catching up";
  EXPECT_FALSE(alone({3, 0, 1}, {0, 0, 0})) << "ahead in the path, at rest";
  EXPECT_FALSE(alone({3, 0, 1}, {5, 0, 0})) << "ahead, slower than the grain";
  EXPECT_TRUE(alone({3, 0, 1}, {20, 0, 0})) << "debris thrown ahead, faster than the grain";
  EXPECT_TRUE(alone({3, 3, 1}, {0, 0, 0})) << "ahead but beside the path";
  EXPECT_TRUE(alone({0, 3, 1}, {0, 1, 0})) << "beside, flying away";
  EXPECT_FALSE(alone({0, 3, 1}, {0, -1, 0})) << "beside, coming back";
  EXPECT_FALSE(alone({1.05, 0, 1}, {20, 0, 0})) << "ahead within the clearance";
  EXPECT_TRUE(alone({3, 0, -1}, {0, 0, 0})) << "under the grain's box";

  // One particle that can meet it decides; eroded particles and those past `count` do not count.
  sph::Particles p = loose_particles({{-2, 0, 1}, {3, 0, 1}, {4, 0, 1}});
  EXPECT_FALSE(g.can_meet_no_particle(p, 3, 0.0, clearance));
  EXPECT_TRUE(g.can_meet_no_particle(p, 1, 0.0, clearance));
  p.flags[1] |= sph::flag_eroded;
  p.flags[2] |= sph::flag_eroded;
  EXPECT_TRUE(g.can_meet_no_particle(p, 3, 0.0, clearance));
  // Later the grain has moved past the particles at rest: at t = 0.6 s its box starts at x = 5.
  sph::Particles q = loose_particles({{-2, 0, 1}, {3, 0, 1}, {4, 0, 1}});
  EXPECT_FALSE(g.can_meet_no_particle(q, 3, 0.5, clearance));
  EXPECT_TRUE(g.can_meet_no_particle(q, 3, 0.6, clearance));
}

// Hysteresis at the turn of an indentation: once the unloading grain has found no particle in
// contact, it touches nothing again, even a particle that springs back into its way. The unit sphere
// goes down at 1 m/s to its turn at t = 0.5 s (lowest point at z = -0.5) and back up.
TEST(GrainContact, UnloadingGrainThatLostContactStaysReleased) {
  const GrainPath path = IndentationPath{{0, 0, 0}, {0, 0, -1}, 0.5, 0.0, true};
  auto grain = [&] { return GrainContact(RigidSurface::sphere({0, 0, 0}, 1.0), {0, 0, -1.0}, path, stiffness(100.0), 1); };
  sph::Particles p = loose_particles({{0, 0, -0.3}});
  std::vector<Vec3> f(1);
  GrainContact g = grain();
  g.evaluate(p, 0.4, 0.1, f);  // loading: 0.1 deep
  EXPECT_EQ(g.contacts(), 1u);
  EXPECT_FALSE(g.released());
  f.assign(1, {});
  g.evaluate(p, 0.6, 0.2, f);  // unloading, lowest point at -0.4: still 0.1 deep
  EXPECT_EQ(g.contacts(), 1u);
  EXPECT_FALSE(g.released());
  f.assign(1, {});
  g.evaluate(p, 0.75, 0.15, f);  // lowest point at -0.25: clear
  EXPECT_EQ(g.contacts(), 0u);
  EXPECT_TRUE(g.released());
  p.position[0] = {0, 0, -0.2};  // springs back 0.04 into the grain's way at t = 0.76
  f.assign(1, {});
  g.evaluate(p, 0.76, 0.01, f);
  EXPECT_EQ(g.contacts(), 0u);
  EXPECT_EQ(f[0], (Vec3{}));
  EXPECT_EQ(g.force_on_grain(), (Vec3{}));
  // Without the latch the same particle is in contact (what the latch removes).
  GrainContact fresh = grain();
  f.assign(1, {});
  fresh.evaluate(p, 0.76, 0.01, f);
  EXPECT_EQ(fresh.contacts(), 1u);
  EXPECT_LT(f[0].z, 0.0);  // pushed down, out of the sphere's bottom
  EXPECT_FALSE(fresh.released());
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
// Hertz indentation, the Coulomb ratio of a sliding sphere, the momentum balance with the supports
// and the same grain force for 1 and 2 threads are problems of `scribesph verify`
// (src/verify/contact_problems.cpp: set-up, measures and tolerances); the suite runs them as
// `scribesph verify --quick` (ctest verify.quick), with the tolerances these tests had. The energy
// balance is cheap and runs here too, through the same function.

// Without friction and without artificial viscosity nothing dissipates: the work the grain does
// goes into kinetic and internal energy and the penalty springs, W = K + U + E_springs (3 %).
TEST(GrainContactSolver, FrictionlessContactConservesEnergy) {
  scribesph::testing::expect_all_pass(verify::run_problem("energy_grain", false));
}

// A small scribing case through the whole set-up path (case -> workpiece -> build_grain -> solver):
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
  setup::GrainSettings grain;
  grain.shape = geometry::shapes::Tetra::with_preset("paper_40ms");
  grain.depth_of_cut = depth_of_cut;
  grain.start_gap = 1e-6;
  grain.speed = 100.0;  // five times the paper's, to keep the test short (still 1 % of the sound speed)
  grain.friction = 0.35;
  c.grains = {grain};
  return c;
}

double scribing_peak_normal_force(double depth_of_cut) {
  setup::Case c = scribing_case(depth_of_cut);
  setup::Workpiece w = setup::build_workpiece(c);
  setup::Grain grain = setup::build_grain(c, w);
  sph::Solver solver(w.particles, std::move(w.materials), w.solver, grain.contact.get());
  solver.initialise();
  const double end = (grain.travel_to_block + 14e-6) / c.grains.front().speed;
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
  setup::Grain grain = setup::build_grain(c, w);
  sph::Solver solver(w.particles, std::move(w.materials), w.solver, grain.contact.get());
  solver.initialise();
  auto total = [&] {
    const sph::EnergyMomentum e = solver.energy_momentum();
    return e.total_kinetic() + e.total_internal() + grain.contact->spring_energy() +
           grain.contact->friction_heat(e.external_work) - grain.contact->contact_work();
  };
  const double e0 = total();
  const double end = (grain.travel_to_block + 14e-6) / c.grains.front().speed;
  double drift = 0.0;
  while (solver.time() < end) {
    solver.step();
    drift = std::max(drift, std::abs(total() - e0));
  }
  const double work = grain.contact->contact_work();
  *heat_share = grain.contact->friction_heat(solver.energy_momentum().external_work) / work;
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
