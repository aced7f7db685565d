// Restart identity at the solver level: a block run for N steps, and the same block run for N/2 steps,
// written to a checkpoint file, loaded into a brand-new solver and run for the other N/2 steps, end in
// the same state to the last bit: every particle field, the clock, the supports' impulse, the
// neighbour lists (same pairs, same order, same number of rebuilds). The velocities are large enough
// that the lists are rebuilt several times in both halves, and the JH-2 block yields, damages and
// erodes, so the rebuild decisions and the active mask are part of what must be reproduced.
//
// Another external force (the grain) is one more Scenario: its state goes into the checkpoint's
// optional block and is restored by the scenario's own hooks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "sph/solver_fixture.hpp"
#ifdef SCRIBESPH_HAVE_GRAIN_CONTACT
#include "setup/grain.hpp"
#endif

namespace {
namespace fs = std::filesystem;
using namespace scribesph;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The first differing particle field, or "" when the two are identical to the bit.
std::string first_difference(const sph::Particles& a, const sph::Particles& b) {
  if (a.size() != b.size()) return "size";
  if (!same_bits(a.position, b.position)) return "position";
  if (!same_bits(a.velocity, b.velocity)) return "velocity";
  if (!same_bits(a.acceleration, b.acceleration)) return "acceleration";
  if (!same_bits(a.mass, b.mass)) return "mass";
  if (!same_bits(a.density, b.density)) return "density";
  if (!same_bits(a.reference_density, b.reference_density)) return "reference_density";
  if (!same_bits(a.material, b.material)) return "material";
  for (std::size_t i = 0; i < a.size(); ++i) {
    const material::PointState &s = a.state[i], &t = b.state[i];
    const double u[] = {s.deviatoric_stress.xx, s.deviatoric_stress.yy, s.deviatoric_stress.zz,
                        s.deviatoric_stress.xy, s.deviatoric_stress.yz, s.deviatoric_stress.xz,
                        s.pressure, s.effective_plastic_strain, s.damage, s.bulking_pressure};
    const double v[] = {t.deviatoric_stress.xx, t.deviatoric_stress.yy, t.deviatoric_stress.zz,
                        t.deviatoric_stress.xy, t.deviatoric_stress.yz, t.deviatoric_stress.xz,
                        t.pressure, t.effective_plastic_strain, t.damage, t.bulking_pressure};
    if (std::memcmp(u, v, sizeof u) != 0 || s.failed != t.failed) return fmt::format("state of particle {}", i);
  }
  if (!same_bits(a.sound_speed, b.sound_speed)) return "sound_speed";
  if (!same_bits(a.specific_internal_energy, b.specific_internal_energy)) return "specific_internal_energy";
  if (!same_bits(a.id, b.id)) return "id";
  if (!same_bits(a.flags, b.flags)) return "flags";
  if (!same_bits(a.faces, b.faces)) return "faces";
  return "";
}

bool same_lists(const sph::NeighbourList& a, const sph::NeighbourList& b, std::size_t n) {
  if (a.total_pairs() != b.total_pairs()) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = a.of(i), y = b.of(i);
    if (x.size() != y.size() || !std::equal(x.begin(), x.end(), y.begin())) return false;
  }
  return true;
}

// A run of a case, with an optional external force whose state is checkpointed by the hooks.
struct Scenario {
  setup::Case c;
  unsigned seed = 1;
  double velocity_amplitude = 0.0;
  int steps = 40;
  // Builds the external force for a workpiece (nullptr: none).
  std::function<std::unique_ptr<sph::ExternalForce>(const setup::Workpiece&)> make_external =
      [](const setup::Workpiece&) { return nullptr; };
  std::function<std::optional<contact::GrainContactState>(const sph::ExternalForce*)> save_external =
      [](const sph::ExternalForce*) { return std::nullopt; };
  std::function<void(sph::ExternalForce*, const contact::GrainContactState&)> restore_external =
      [](sph::ExternalForce*, const contact::GrainContactState&) {};
};

struct Running {
  setup::Workpiece workpiece;
  sph::Particles particles;  // owned here, so that a restarted run can hold loaded particles
  std::unique_ptr<sph::ExternalForce> external;
  std::unique_ptr<sph::Solver> solver;
};

std::unique_ptr<Running> start(const Scenario& s) {
  auto r = std::make_unique<Running>();
  r->workpiece = setup::build_workpiece(s.c);
  r->particles = r->workpiece.particles;
  scribesph::testing::randomise_velocities(r->particles, s.seed, s.velocity_amplitude);
  r->external = s.make_external(r->workpiece);
  r->solver = std::make_unique<sph::Solver>(r->particles, std::move(r->workpiece.materials), r->workpiece.solver,
                                            r->external.get());
  r->solver->initialise();
  return r;
}

std::unique_ptr<Running> restart(const Scenario& s, const fs::path& file) {
  io::Checkpoint ck = io::read_checkpoint(file);
  auto r = std::make_unique<Running>();
  r->workpiece = setup::build_workpiece(s.c);  // materials and parameters; its particles are unused
  r->particles = std::move(ck.particles);
  r->external = s.make_external(r->workpiece);
  if (r->external) {
    EXPECT_TRUE(ck.grains.size() == 1);
    if (!ck.grains.empty()) s.restore_external(r->external.get(), ck.grains.front());
  }
  r->solver = std::make_unique<sph::Solver>(r->particles, std::move(r->workpiece.materials), r->workpiece.solver,
                                            r->external.get());
  r->solver->restore(ck.solver);
  return r;
}

void checkpoint(const Scenario& s, const Running& r, const fs::path& file) {
  const std::optional<contact::GrainContactState> grain = s.save_external(r.external.get());
  std::vector<const contact::GrainContactState*> grains;
  if (grain) grains.push_back(&*grain);
  io::write_checkpoint(file, "# test", r.particles, r.solver->checkpoint(), grains, io::OutputBookkeeping{});
}

void expect_restart_identity(const Scenario& s) {
  const fs::path file = fs::temp_directory_path() /
                        fmt::format("scribesph_restart_{}_{}.bin", ::getpid(),
                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const int half = s.steps / 2;

  auto whole = start(s);
  for (int k = 0; k < s.steps; ++k) whole->solver->step();

  std::size_t builds_at_checkpoint = 0;
  {
    auto first = start(s);
    for (int k = 0; k < half; ++k) first->solver->step();
    builds_at_checkpoint = first->solver->neighbours().builds();
    checkpoint(s, *first, file);
  }  // the first solver is gone: nothing but the file carries over
  auto second = restart(s, file);
  EXPECT_EQ(second->solver->neighbours().builds(), builds_at_checkpoint);
  for (int k = 0; k < s.steps - half; ++k) second->solver->step();
  fs::remove(file);

  const sph::Solver &a = *whole->solver, &b = *second->solver;
  EXPECT_EQ(first_difference(whole->particles, second->particles), "");
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_TRUE(same_bits(a.time(), b.time()));
  EXPECT_TRUE(same_bits(a.dt(), b.dt()));
  EXPECT_TRUE(same_bits(a.first_dt(), b.first_dt()));
  const Vec3 ra = a.fixed_reaction_impulse(), rb = b.fixed_reaction_impulse();
  EXPECT_TRUE(same_bits(ra.x, rb.x) && same_bits(ra.y, rb.y) && same_bits(ra.z, rb.z));
  EXPECT_EQ(a.neighbours().builds(), b.neighbours().builds());
  EXPECT_TRUE(same_lists(a.neighbours(), b.neighbours(), whole->particles.size()));
  // The test means something only if the lists were rebuilt after the checkpoint.
  EXPECT_GT(a.neighbours().builds(), builds_at_checkpoint + 1);
  EXPECT_GT(builds_at_checkpoint, 1u);
  if (s.save_external(whole->external.get())) {
    const auto ga = *s.save_external(whole->external.get()), gb = *s.save_external(second->external.get());
    EXPECT_TRUE(same_bits(ga.tangential_history, gb.tangential_history));
    EXPECT_TRUE(same_bits(ga.contact_work, gb.contact_work));
    EXPECT_TRUE(same_bits(ga.particle_force, gb.particle_force));
    EXPECT_TRUE(same_bits(ga.force_on_grain.x, gb.force_on_grain.x) && same_bits(ga.force_on_grain.y, gb.force_on_grain.y) &&
                same_bits(ga.force_on_grain.z, gb.force_on_grain.z));
    EXPECT_TRUE(same_bits(ga.last_time, gb.last_time));
    EXPECT_GT(ga.contacts, 0u);  // the grain touched the block by the end
  }
}

TEST(Restart, ElasticBlockContinuesBitForBit) {
  Scenario s;
  s.c = scribesph::testing::block_case(7, 6, 5);
  scribesph::testing::with_viscosity_and_artificial_stress(s.c);
  s.c.workpiece.fixed = {"bottom"};
  s.velocity_amplitude = 400.0;
  expect_restart_identity(s);
}

TEST(Restart, JH2BlockWithDamageAndErosionContinuesBitForBit) {
  Scenario s;
  s.c = scribesph::testing::block_case(7, 6, 5);
  scribesph::testing::with_viscosity_and_artificial_stress(s.c);
  s.c.workpiece.fixed = {"bottom"};
  s.c.materials = {setup::MaterialSettings{"solid", "jh2", "sic_matrix", {{"FS", "0.02"}}}};
  s.velocity_amplitude = 600.0;
  s.steps = 60;
  // Damage and erosion must happen for the test to cover them.
  auto probe = start(s);
  for (int k = 0; k < s.steps; ++k) probe->solver->step();
  std::size_t eroded = 0, damaged = 0;
  for (std::size_t i = 0; i < probe->particles.size(); ++i) {
    eroded += probe->particles.is_eroded(i);
    damaged += probe->particles.state[i].damage > 0.0;
  }
  EXPECT_GT(damaged, 0u);
  EXPECT_GT(eroded, 0u);
  expect_restart_identity(s);
}

TEST(Restart, RestoreRefusesACheckpointOfAnotherModel) {
  Scenario s;
  s.c = scribesph::testing::block_case(3, 3, 3);
  auto r = start(s);
  sph::SolverCheckpoint saved = r->solver->checkpoint();
  saved.neighbour_build_positions.pop_back();
  EXPECT_THROW(r->solver->restore(saved), InputError);
}

#ifdef SCRIBESPH_HAVE_GRAIN_CONTACT
// A sphere pressed into the block: the contact's friction history and work must continue too.
TEST(Restart, BlockUnderAGrainContinuesBitForBit) {
  Scenario s;
  s.c = scribesph::testing::block_case(8, 8, 6);
  scribesph::testing::with_viscosity_and_artificial_stress(s.c);
  s.c.workpiece.fixed = {"bottom"};
  setup::GrainSettings grain;
  grain.shape = geometry::shapes::Sphere::Parameters{3e-6};
  grain.speed = 200.0;
  grain.start = Vec3{-1.5e-6, 0.0, -1.5e-6};  // the corner particles of the front top edge in contact
  s.c.grains = {grain};
  s.velocity_amplitude = 300.0;
  auto contact_of = [](const sph::ExternalForce* f) { return dynamic_cast<const contact::GrainContact*>(f); };
  s.make_external = [c = s.c](const setup::Workpiece& w) -> std::unique_ptr<sph::ExternalForce> {
    return std::move(setup::build_grain(c, w).contact);
  };
  s.save_external = [contact_of](const sph::ExternalForce* f) -> std::optional<contact::GrainContactState> {
    if (!f) return std::nullopt;
    return contact_of(f)->contact_state();
  };
  s.restore_external = [](sph::ExternalForce* f, const contact::GrainContactState& g) {
    dynamic_cast<contact::GrainContact*>(f)->restore(g);
  };
  expect_restart_identity(s);
}
#else
TEST(Restart, BlockUnderAGrainContinuesBitForBit) {
  GTEST_SKIP() << "contact::GrainContact is not implemented in this build (src/contact/grain_contact.cpp)";
}
#endif

}  // namespace
