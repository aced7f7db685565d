// The census of a workpiece (setup/census) against the workpiece built particle by particle: every
// count `scribesph info` reports must be the build's, for fibres of every orientation and packing,
// pores in each location, fixed faces and velocity regions; the memory estimate against the
// solver's own count once built; and the available memory read from /proc/meminfo and the cgroup
// files.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "driver/model_memory.hpp"
#include "io/case_reader.hpp"
#include "setup/build.hpp"
#include "setup/census.hpp"
#include "setup/grain.hpp"
#include "sph/solver.hpp"

namespace {
using namespace scribesph;

setup::Case read(const std::string& workpiece_extra, const std::string& size = R"(["41 um", "30 um", "23 um"])") {
  const std::string text = R"(
[run]
end_time = "1 us"
[workpiece]
size = )" + size + R"(
spacing = "1 um"
material = "matrix"
fixed = ["bottom", "back", "front_lower_half"]
)" + workpiece_extra + R"(
[materials.matrix]
model = "jh2"
preset = "sic_matrix"
[materials.fiber]
model = "jh2"
preset = "sic_fiber"
)";
  return io::read_case(io::parse_case_text(text, "census.toml"), "census.toml");
}

void expect_census_is_build(const setup::Case& c, const std::string& what) {
  SCOPED_TRACE(what);
  const setup::Workpiece w = setup::build_workpiece(c);
  const setup::WorkpieceCensus census = setup::census_workpiece(c);
  EXPECT_TRUE(census.exact);
  EXPECT_EQ(census.particles, w.particles.size());
  EXPECT_EQ(census.particles_per_material, w.particles_per_material);
  EXPECT_EQ(census.material_names, w.material_names);
  EXPECT_EQ(census.fiber_ratio, w.fiber_ratio);
  EXPECT_EQ(census.pores_removed, w.pores_removed);
  EXPECT_EQ(census.fixed_particles, w.fixed_particles);
  for (const std::uint8_t bit : {1, 2, 4, 8, 16, 32, 64}) {
    const auto built = std::count_if(w.particles.faces.begin(), w.particles.faces.end(),
                                     [bit](std::uint8_t f) { return (f & bit) != 0; });
    EXPECT_EQ(census.on_face(bit), static_cast<std::size_t>(built)) << "face bit " << int(bit);
  }
  double fastest = 0.0, lightest = 1e300;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    fastest = std::max(fastest, w.materials[w.particles.material[i]]->reference_sound_speed() + norm(w.particles.velocity[i]));
    lightest = std::min(lightest, w.particles.mass[i]);
  }
  EXPECT_DOUBLE_EQ(census.max_signal_speed, fastest);
  EXPECT_DOUBLE_EQ(census.min_particle_mass, lightest);
}

TEST(Census, CountsEqualTheBuiltWorkpiece) {
  expect_census_is_build(read(""), "plain block");
  for (const char* orientation : {"transversal", "normal", "longitudinal", "[0.6, 0.0, 0.8]", "[0.48, 0.6, 0.64]"})
    for (const char* packing : {"square", "hexagonal"}) {
      const std::string o = orientation[0] == '[' ? orientation : fmt::format("\"{}\"", orientation);
      expect_census_is_build(read(fmt::format(R"(
[workpiece.fibers]
material = "fiber"
diameter = "7 um"
pitch = "9 um"
orientation = {}
packing = "{}"
)", o, packing)), fmt::format("fibres {} {}", orientation, packing));
    }
}

TEST(Census, PoresAndRegionsEqualTheBuiltWorkpiece) {
  const std::string fibers = R"(
[workpiece.fibers]
material = "fiber"
diameter = "7 um"
pitch = "9 um"
orientation = "transversal"
)";
  for (const char* location : {"anywhere", "matrix", "interface"}) {
    expect_census_is_build(read(fibers + fmt::format(R"(
[workpiece.porosity]
volume_fraction = 0.04
pore_diameter = "3 um"
seed = 5
location = "{}"
)", location)), location);
  }
  expect_census_is_build(read(R"(
initial_velocity = ["0 m/s", "0 m/s", "-3 m/s"]
[[workpiece.velocity_region]]
min = ["0 um", "-5 um", "-5 um"]
max = ["10 um", "5 um", "0 um"]
velocity = ["40 m/s", "0 m/s", "0 m/s"]
)"), "velocity region");
  const setup::Case empty_region = read(R"(
[[workpiece.velocity_region]]
min = ["0.6 um", "0.1 um", "-0.9 um"]
max = ["0.9 um", "0.4 um", "-0.6 um"]
velocity = ["40 m/s", "0 m/s", "0 m/s"]
)");
  EXPECT_THROW(setup::build_workpiece(empty_region), InputError);
  try {
    setup::census_workpiece(empty_region);
    ADD_FAILURE() << "no error for a velocity region without particles";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("census.toml: workpiece.velocity_region[0]"), std::string::npos) << e.what();
  }
}

// `info` sets the grain up against the stand-in workpiece (the lattice's corners): everything it
// reports of the grain must be what the built workpiece gives.
TEST(Census, TheStandInGivesTheGrainOfTheBuiltWorkpiece) {
  const setup::Case c = io::load_case("", {});  // the built-in demo: fibres, a tetra grain
  const setup::Workpiece built = setup::build_workpiece(c);
  const setup::Workpiece stand_in = setup::stand_in_workpiece(c, setup::census_workpiece(c));
  const setup::Grain a = setup::build_grain(c, built), b = setup::build_grain(c, stand_in);
  EXPECT_EQ(a.travel_to_block, b.travel_to_block);
  EXPECT_EQ(a.travel_through_block, b.travel_through_block);
  EXPECT_EQ(a.p_wave_modulus, b.p_wave_modulus);
  EXPECT_EQ(a.contact->stable_dt(built.particles), b.contact->stable_dt(stand_in.particles));
  EXPECT_EQ(a.contact->leaving_time(built.particles, built.lattice.spacing),
            b.contact->leaving_time(stand_in.particles, stand_in.lattice.spacing));
}

// The estimate's solver part, built: Solver::memory_bytes of the initialised model is below the
// estimate (interior neighbours for every particle is an upper bound) and not far below it on a
// block with few surface particles.
TEST(Census, MemoryEstimateBoundsTheBuiltSolver) {
  const setup::Case c = read("", R"(["30 um", "30 um", "30 um"])");
  const driver::MemoryEstimate estimate = driver::estimate_memory(c, setup::census_workpiece(c));
  setup::Workpiece w = setup::build_workpiece(c);
  sph::Solver solver(w.particles, std::move(w.materials), w.solver);
  solver.initialise();
  const double built = static_cast<double>(solver.memory_bytes());
  EXPECT_LE(built, estimate.solver_bytes);
  EXPECT_GT(built, 0.8 * estimate.solver_bytes);  // 27 000 particles, 19 % of them within 2.8 spacings of a face
  // The estimate's neighbours: the lattice offsets shorter than 2 h (1 + skin) = 2.808 spacings,
  // |offset|^2 = 1 .. 6 spacings^2 (7 is no sum of three squares, 8 = 2.83^2 is outside):
  // 6 + 12 + 8 + 6 + 24 + 24.
  EXPECT_EQ(estimate.neighbours_per_particle, 80u);
}

TEST(Census, AvailableMemoryIsTheSmallerOfMemAvailableAndTheCgroupLimit) {
  const std::string meminfo = "MemTotal:       32000000 kB\nMemFree:  100 kB\nMemAvailable:   16000000 kB\n";
  const driver::AvailableMemory plain = driver::available_memory_from(meminfo, "", "");
  ASSERT_TRUE(plain.bytes);
  EXPECT_DOUBLE_EQ(*plain.bytes, 16000000.0 * 1024);
  EXPECT_EQ(plain.source, "MemAvailable");
  const driver::AvailableMemory unlimited = driver::available_memory_from(meminfo, "max\n", "123\n");
  EXPECT_DOUBLE_EQ(*unlimited.bytes, 16000000.0 * 1024);
  const driver::AvailableMemory limited = driver::available_memory_from(meminfo, "8000000000\n", "1000000000\n");
  EXPECT_DOUBLE_EQ(*limited.bytes, 7e9);
  EXPECT_NE(limited.source.find("control group"), std::string::npos);
  EXPECT_FALSE(driver::available_memory_from("", "", "").bytes);
}

TEST(Census, TooLargeModelsAreRefusedNamingTheFileAndKey) {
  const setup::Case c = read("");
  driver::MemoryEstimate e;
  e.particles = 5'000'000'000ull;
  e.solver_bytes = 5e12;
  driver::AvailableMemory available{2e10, "MemAvailable"};
  try {
    driver::check_memory(c, e, available, true);  // --force does not pass the 32-bit index limit
    ADD_FAILURE() << "5e9 particles accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("census.toml: workpiece.spacing"), std::string::npos) << err.what();
  }
  e.particles = 1'000'000'000ull;
  e.solver_bytes = 1e12;
  try {
    driver::check_memory(c, e, available, false);
    ADD_FAILURE() << "1 TB accepted with 20 GB available";
  } catch (const InputError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("census.toml: workpiece.spacing"), std::string::npos) << what;
    EXPECT_NE(what.find("20 GB is available (MemAvailable)"), std::string::npos) << what;
    EXPECT_NE(what.find("--force"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(driver::check_memory(c, e, available, true));
  e.solver_bytes = 1e9;
  EXPECT_NO_THROW(driver::check_memory(c, e, available, false));
}

}  // namespace
