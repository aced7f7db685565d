// The GPU backend's own code (src/gpu/backend.hpp) on the host executor against the CPU solver: the
// same pair terms, the same lane order, the same material and contact functions, the same
// neighbour lists; the host executor's reductions are serial in index order as the CPU's are, so
// every field must agree bit for bit. On a GPU the same code runs with a tree-shaped reduction and
// the device's exp/log/pow; tests/gpu_agreement.py compares that with a tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "contact/penalty.hpp"
#include "gpu/device_setup.hpp"
#include "gpu/device_solver.hpp"
#include "gpu/host_executor.hpp"
#include "sph/solver_fixture.hpp"

namespace scribesph {
namespace {

using testing::block_case;
using testing::make_run;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

// Every particle field the outputs read, bit for bit; the number of differing particles on failure.
void expect_same_particles(const sph::Particles& cpu, const sph::Particles& device) {
  ASSERT_EQ(cpu.size(), device.size());
  std::size_t differ = 0, first = cpu.size();
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    const material::PointState &a = cpu.state[i], &b = device.state[i];
    const bool same = same_bits(cpu.position[i], device.position[i]) && same_bits(cpu.velocity[i], device.velocity[i]) &&
                      same_bits(cpu.acceleration[i], device.acceleration[i]) &&
                      same_bits(cpu.density[i], device.density[i]) &&
                      same_bits(cpu.specific_internal_energy[i], device.specific_internal_energy[i]) &&
                      same_bits(cpu.dissipative_acceleration[i], device.dissipative_acceleration[i]) &&
                      same_bits(cpu.external_acceleration[i], device.external_acceleration[i]) &&
                      same_bits(cpu.external_work[i], device.external_work[i]) &&
                      same_bits(a.pressure, b.pressure) && same_bits(a.deviatoric_stress.xy, b.deviatoric_stress.xy) &&
                      same_bits(a.deviatoric_stress.xx, b.deviatoric_stress.xx) &&
                      same_bits(a.effective_plastic_strain, b.effective_plastic_strain) &&
                      same_bits(a.damage, b.damage) && a.failed == b.failed && cpu.flags[i] == device.flags[i];
    if (!same) {
      ++differ;
      if (first == cpu.size()) first = i;
    }
  }
  EXPECT_EQ(differ, 0u) << "first differing particle " << first;
}

TEST(GpuBackendOnHost, ElasticBlockWithViscosityAndArtificialStressMatchesCpuSolverBitForBit) {
  // A free 9 x 8 x 7 elastic block with random velocities (5 m/s): compression and tension,
  // viscosity and artificial stress on.
  setup::Case c = block_case(9, 8, 7);
  testing::with_viscosity_and_artificial_stress(c);
  verify::Run cpu = make_run(c), dev = make_run(c);
  testing::randomise_velocities(cpu.workpiece.particles, 7, 5.0);
  testing::randomise_velocities(dev.workpiece.particles, 7, 5.0);
  // Drifting at 30 m/s besides: the lists are rebuilt every ~50 steps.
  for (sph::Particles* p : {&cpu.workpiece.particles, &dev.workpiece.particles})
    for (Vec3& v : p->velocity) v.x += 30.0;
  cpu.solver->initialise();
  dev.solver->initialise();
  const auto device = gpu::make_host_backend(gpu::backend_input(*dev.solver, dev.workpiece.particles, nullptr), nullptr);
  constexpr int steps = 300;
  for (int s = 0; s < steps; ++s) {
    cpu.solver->step();
    device->step();
  }
  EXPECT_GT(device->neighbour_builds(), 1u) << "the lists were never rebuilt: lengthen the run";
  EXPECT_EQ(device->steps(), cpu.solver->steps());
  EXPECT_TRUE(same_bits(device->time(), cpu.solver->time()));
  EXPECT_TRUE(same_bits(device->dt(), cpu.solver->dt()));
  EXPECT_EQ(device->first_problem(), cpu.workpiece.particles.size());
  gpu::copy_back(*device, dev.workpiece.particles, *dev.solver, nullptr, false);
  expect_same_particles(cpu.workpiece.particles, dev.workpiece.particles);
}

TEST(GpuBackendOnHost, SlidingSphereWithFrictionMatchesCpuSolverBitForBit) {
  // A sphere (R = 5 spacings) pressed 0.4 spacing into the top layer of a 12 x 10 x 6 block held at its bottom and
  // sliding along x with Coulomb friction 0.35: the contact law, the stored tractions and the grain's
  // bookkeeping (force, works, spring energy) on the host executor against the CPU's GrainContact.
  constexpr double spacing = 1e-6;
  setup::Case c = block_case(12, 10, 6, spacing);
  c.workpiece.fixed = {"bottom"};
  testing::with_viscosity_and_artificial_stress(c);
  const contact::PenaltyParameters k = contact::default_penalty_parameters(testing::test_p_wave_modulus, spacing, 0.35);
  const Vec3 start{3 * spacing, 0.0, -0.9 * spacing}, velocity{60.0, 0.0, -2.0};  // top layer at z = -Δp/2
  verify::GrainRun cpu = verify::make_sphere_run(c, 5 * spacing, start, velocity, k);
  verify::GrainRun dev = verify::make_sphere_run(c, 5 * spacing, start, velocity, k);
  cpu.solver->initialise();
  dev.solver->initialise();
  gpu::HostGrain hooks(*dev.grain);
  const auto device =
      gpu::make_host_backend(gpu::backend_input(*dev.solver, dev.workpiece.particles, dev.grain.get()), &hooks);
  for (int s = 0; s < 400; ++s) {
    cpu.solver->step();
    device->step();
  }
  ASSERT_GT(cpu.grain->contacts(), 0u) << "the sphere lost contact: no test of the contact";
  EXPECT_EQ(dev.grain->contacts(), cpu.grain->contacts());
  EXPECT_TRUE(same_bits(dev.grain->force_on_grain(), cpu.grain->force_on_grain()));
  EXPECT_TRUE(same_bits(dev.grain->contact_work(), cpu.grain->contact_work()));
  EXPECT_TRUE(same_bits(dev.grain->spring_energy(), cpu.grain->spring_energy()));
  EXPECT_TRUE(same_bits(dev.grain->max_penetration(), cpu.grain->max_penetration()));
  EXPECT_TRUE(same_bits(device->reaction_impulse(), cpu.solver->fixed_reaction_impulse()));
  gpu::copy_back(*device, dev.workpiece.particles, *dev.solver, dev.grain.get(), true);
  expect_same_particles(cpu.workpiece.particles, dev.workpiece.particles);
  // The full copy gives the CPU solver the device's neighbour-list reference and impulse, and the
  // grain its tractions: a checkpoint written now is the CPU run's.
  EXPECT_TRUE(cpu.solver->checkpoint() == dev.solver->checkpoint());
  EXPECT_EQ(cpu.grain->contact_state().tangential_history, dev.grain->contact_state().tangential_history);
}

std::size_t coarse_count(const sph::Particles& p) {
  return static_cast<std::size_t>(std::count(p.smoothing_length.begin(), p.smoothing_length.end(),
                                             2.0 * p.smoothing_length[0]));
}

TEST(GpuBackendOnHost, GradedBlockMatchesCpuSolverBitForBit) {
  // 16 x 8 x 8 um, fine over the first 6 um, 2 um cubes beyond, random velocities and a drift: the
  // per-pair h_ij in both stages, the lists of (R_i + R_j)/2 and the CFL step of each h_i.
  setup::Case c = verify::graded_block_case(16, 8, 8, 6e-6, 2);
  testing::with_viscosity_and_artificial_stress(c);
  verify::Run cpu = make_run(c), dev = make_run(c);
  ASSERT_GT(coarse_count(cpu.workpiece.particles), 0u);
  for (verify::Run* r : {&cpu, &dev}) {
    testing::randomise_velocities(r->workpiece.particles, 7, 5.0);
    for (Vec3& v : r->workpiece.particles.velocity) v.x += 30.0;
    r->solver->initialise();
  }
  ASSERT_TRUE(dev.solver->graded());
  const auto device = gpu::make_host_backend(gpu::backend_input(*dev.solver, dev.workpiece.particles, nullptr), nullptr);
  for (int s = 0; s < 300; ++s) {
    cpu.solver->step();
    device->step();
  }
  EXPECT_GT(device->neighbour_builds(), 1u) << "the lists were never rebuilt: lengthen the run";
  EXPECT_TRUE(same_bits(device->dt(), cpu.solver->dt()));
  gpu::copy_back(*device, dev.workpiece.particles, *dev.solver, nullptr, false);
  expect_same_particles(cpu.workpiece.particles, dev.workpiece.particles);
}

TEST(GpuBackendOnHost, ThreeLevelBlockMatchesCpuSolverBitForBit) {
  // 24 x 16 x 16 um, fine over the first 4 um, then 2 um and 4 um cubes: three grids of list
  // radii, a coarse particle looking several fine cells far (k = ⌈(R_i + R_c)/2 / R_c⌉ = 3).
  setup::Case c = verify::graded_block_case(24, 16, 16, 4e-6, 3);
  testing::with_viscosity_and_artificial_stress(c);
  verify::Run cpu = make_run(c), dev = make_run(c);
  const std::vector<double>& h = cpu.workpiece.particles.smoothing_length;
  ASSERT_GT(std::count(h.begin(), h.end(), 4.0 * h[0]), 0) << "no particle on the third level";
  for (verify::Run* r : {&cpu, &dev}) {
    testing::randomise_velocities(r->workpiece.particles, 11, 5.0);
    for (Vec3& v : r->workpiece.particles.velocity) v.y -= 40.0;
    r->solver->initialise();
  }
  const auto device = gpu::make_host_backend(gpu::backend_input(*dev.solver, dev.workpiece.particles, nullptr), nullptr);
  for (int s = 0; s < 200; ++s) {
    cpu.solver->step();
    device->step();
  }
  EXPECT_GT(device->neighbour_builds(), 1u) << "the lists were never rebuilt: lengthen the run";
  gpu::copy_back(*device, dev.workpiece.particles, *dev.solver, nullptr, false);
  expect_same_particles(cpu.workpiece.particles, dev.workpiece.particles);
}

TEST(GpuBackendOnHost, SphereSlidingOntoTheCoarseLevelMatchesCpuSolverBitForBit) {
  // A sphere (R = 5 um) pressed into the top of a 16 x 10 x 8 um block whose fine box is its first
  // 4 um (top 4 um): it slides onto the 2 um cubes, whose penalty stiffness is twice the fine one's.
  constexpr double spacing = 1e-6;
  setup::Case c = verify::graded_block_case(16, 10, 8, 4e-6, 2, 2, 1e-6, 4e-6);
  c.workpiece.fixed = {"bottom"};
  testing::with_viscosity_and_artificial_stress(c);
  const contact::PenaltyParameters k = contact::default_penalty_parameters(testing::test_p_wave_modulus, spacing, 0.35);
  const Vec3 start{3 * spacing, 0.0, -0.9 * spacing}, velocity{100.0, 0.0, -4.0};
  verify::GrainRun cpu = verify::make_sphere_run(c, 5 * spacing, start, velocity, k);
  verify::GrainRun dev = verify::make_sphere_run(c, 5 * spacing, start, velocity, k);
  for (verify::GrainRun* r : {&cpu, &dev}) {
    r->grain->grade_stiffness(c.solver.smoothing_factor * spacing);
    r->solver->initialise();
  }
  gpu::HostGrain hooks(*dev.grain);
  const auto device =
      gpu::make_host_backend(gpu::backend_input(*dev.solver, dev.workpiece.particles, dev.grain.get()), &hooks);
  std::size_t coarse_contacts = 0;
  for (int s = 0; s < 600; ++s) {
    cpu.solver->step();
    device->step();
    const sph::Particles& p = cpu.workpiece.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      coarse_contacts += p.smoothing_length[i] != p.smoothing_length[0] && norm2(cpu.grain->contact_state().particle_force[i]) > 0.0;
  }
  ASSERT_GT(coarse_contacts, 0u) << "the sphere never touched a coarse cube: no test of the graded stiffness";
  EXPECT_EQ(dev.grain->contacts(), cpu.grain->contacts());
  EXPECT_TRUE(same_bits(dev.grain->force_on_grain(), cpu.grain->force_on_grain()));
  EXPECT_TRUE(same_bits(dev.grain->spring_energy(), cpu.grain->spring_energy()));
  gpu::copy_back(*device, dev.workpiece.particles, *dev.solver, dev.grain.get(), true);
  expect_same_particles(cpu.workpiece.particles, dev.workpiece.particles);
  EXPECT_TRUE(cpu.solver->checkpoint() == dev.solver->checkpoint());
}

TEST(GpuBackendOnHost, FlagsTheFirstRunawayParticleAsTheCpuCheckDoes) {
  setup::Case c = block_case(4, 4, 4);
  verify::Run run = make_run(c);
  run.solver->initialise();
  sph::Particles& p = run.workpiece.particles;
  p.velocity[37].x = 1e9;  // far above the speed limit
  p.velocity[41].y = std::nan("");
  const auto device = gpu::make_host_backend(gpu::backend_input(*run.solver, p, nullptr), nullptr);
  EXPECT_EQ(device->first_problem(), 37u);
  ASSERT_TRUE(run.solver->check_health());
  EXPECT_EQ(run.solver->check_health()->particle, 37u);
}

TEST(GpuBackendOnHost, FlagsAStressBeyondTheElasticRangeAsTheCpuCheckDoes) {
  // The verification material (E = 200 GPa): a pure shear s_xy = 60 GPa has a von Mises stress of
  // sqrt(3) 60 = 103.9 GPa, above the range E/2 = 100 GPa; 57 GPa (98.7 GPa) is inside it.
  setup::Case c = block_case(4, 4, 4);
  verify::Run run = make_run(c);
  run.solver->initialise();
  sph::Particles& p = run.workpiece.particles;
  p.state[21].deviatoric_stress.xy = 57e9;
  EXPECT_FALSE(run.solver->check_health());
  p.state[22].deviatoric_stress.xy = 60e9;
  const auto device = gpu::make_host_backend(gpu::backend_input(*run.solver, p, nullptr), nullptr);
  EXPECT_EQ(device->first_problem(), 22u);
  const std::optional<sph::BlowUp> bad = run.solver->check_health();
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->particle, 22u);
  EXPECT_NE(bad->quantity.find("beyond the material's range"), std::string::npos) << bad->quantity;
}

TEST(HostExecutor, ReducesSeriallyInIndexOrderAndScansExactly) {
  const gpu::HostExecutor exec;
  // 1e16 + 1 + 1 - 1e16: 0 from left to right (each 1 is lost), 2 in any order that adds the ones
  // first. The serial order is the contract.
  const double v[4] = {1e16, 1.0, 1.0, -1e16};
  const double sum = exec.reduce(4, 0.0, [&](std::size_t i) { return v[i]; }, [](double a, double b) { return a + b; });
  EXPECT_EQ(sum, 0.0);
  const std::uint32_t counts[5] = {3, 0, 2, 7, 1};
  std::uint64_t offsets[6];
  exec.exclusive_scan(counts, offsets, 5);
  const std::uint64_t expected[6] = {0, 3, 3, 5, 12, 13};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(offsets[i], expected[i]);
}

}  // namespace
}  // namespace scribesph
