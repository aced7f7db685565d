// Case files: the schema's defaults and units, --set overrides, the resolved case read back to an
// equal Case, and a table of malformed inputs each refused with a one-line message naming the file,
// the key (and the line) and the reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <utility>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/case_reader.hpp"

namespace {
using scribesph::InputError;
using scribesph::Vec3;
namespace io = scribesph::io;
namespace setup = scribesph::setup;
namespace geometry = scribesph::geometry;

constexpr double pi = 3.14159265358979323846;

// Units convert by multiplying ("40 um" = 40 * 1e-6), which may differ from the literal 40e-6 in
// the last bit.
void expect_vec_eq(const Vec3& actual, const Vec3& expected) {
  EXPECT_DOUBLE_EQ(actual.x, expected.x);
  EXPECT_DOUBLE_EQ(actual.y, expected.y);
  EXPECT_DOUBLE_EQ(actual.z, expected.z);
}

setup::Case read(const std::string& text, const std::vector<std::string>& sets = {},
                 const std::string& source = "test.toml") {
  toml::table table = io::parse_case_text(text, source);
  io::apply_overrides(table, sets, source);
  return io::read_case(table, source);
}

// The smallest valid case: a block of one elastic material, run for a time.
const std::string minimal = R"(
[run]
end_time = "1 us"
[workpiece]
size = ["10 um", "10 um", "10 um"]
spacing = "1 um"
material = "m"
[materials.m]
model = "elastic"
)";

TEST(CaseReader, DefaultsOfTheSchema) {
  const setup::Case c = read(minimal);
  EXPECT_EQ(c.source, "test.toml");
  EXPECT_DOUBLE_EQ(*c.run.end_time, 1e-6);
  EXPECT_FALSE(c.run.travel);
  EXPECT_TRUE(c.solver == setup::SolverSettings{});
  EXPECT_EQ(c.solver.kernel, setup::KernelKind::wendland_c2);
  EXPECT_DOUBLE_EQ(c.solver.smoothing_factor, 1.3);
  EXPECT_DOUBLE_EQ(c.solver.cfl, 0.55);  // docs/stability.md
  EXPECT_EQ(c.solver.failure, setup::FailureMode::erode);
  EXPECT_EQ(c.workpiece.fixed,
            (std::vector<std::string>{"bottom", "back", "left", "right", "front_lower_half"}));
  EXPECT_EQ(c.workpiece.initial_velocity, Vec3{});
  EXPECT_TRUE(c.workpiece.velocity_regions.empty());
  EXPECT_FALSE(c.workpiece.fibers);
  EXPECT_FALSE(c.workpiece.porosity);
  EXPECT_FALSE(c.workpiece.grading);
  EXPECT_EQ(c.workpiece.levels(), 1);
  ASSERT_EQ(c.materials.size(), 1u);
  EXPECT_EQ(c.materials[0].name, "m");
  EXPECT_EQ(c.materials[0].model, "elastic");
  EXPECT_EQ(c.materials[0].preset, "");
  EXPECT_TRUE(c.materials[0].overrides.empty());
  EXPECT_TRUE(c.grains.empty());
  EXPECT_TRUE(c.output == setup::OutputSettings{});
  EXPECT_EQ(c.output.directory, "results/case");
  EXPECT_DOUBLE_EQ(c.output.force_sample_rate, 100e6);
}

TEST(CaseReader, DefaultsOfGrainAndFibres) {
  const setup::Case c = read(minimal + R"(
[workpiece.fibers]
material = "m"
[tool]
preset = "paper_20ms"
depth_of_cut = "5 um"
)");
  ASSERT_TRUE(c.workpiece.fibers);
  const setup::FiberSettings& f = *c.workpiece.fibers;
  EXPECT_DOUBLE_EQ(f.diameter, 15e-6);
  EXPECT_DOUBLE_EQ(f.pitch, 17e-6);
  EXPECT_EQ(f.orientation, setup::FiberOrientation::transversal);
  EXPECT_EQ(f.axis, (Vec3{0, 1, 0}));
  EXPECT_EQ(f.packing, setup::FiberPacking::square);
  ASSERT_EQ(c.grains.size(), 1u);
  const setup::GrainSettings& t = c.grains.front();
  ASSERT_TRUE(std::holds_alternative<geometry::shapes::Tetra::Parameters>(t.shape));
  EXPECT_EQ(std::get<geometry::shapes::Tetra::Parameters>(t.shape).preset, "paper_20ms");
  EXPECT_DOUBLE_EQ(t.depth_of_cut, 5e-6);
  EXPECT_DOUBLE_EQ(t.start_gap, 2e-6);
  EXPECT_DOUBLE_EQ(t.speed, 20.0);
  EXPECT_EQ(t.direction, (Vec3{1, 0, 0}));
  EXPECT_FALSE(t.start);
  EXPECT_DOUBLE_EQ(t.friction, 0.35);
  EXPECT_DOUBLE_EQ(t.inclination, 0.0);
  EXPECT_DOUBLE_EQ(t.stiffness_scale, 1.0);
}

TEST(CaseReader, UnitsAndPlainSINumbers) {
  const setup::Case c = read(R"(
[run]
end_time = 2e-6
[solver]
smoothing_factor = "1.5"
[workpiece]
size = [1.2e-5, "0.012 mm", "12000 nm"]
spacing = "0.5 um"
material = "m"
initial_velocity = ["5 mm/s", 0, "-1 m/s"]
[materials.m]
model = "jh2"
preset = "sic_matrix"
G = "170 GPa"
FS = 0.3
D2 = 1
[tool]
preset = "paper_40ms"
speed = "2400 m/min"
depth_of_cut = "0.005 mm"
inclination = "1 deg"
direction = [2, 0, 0]
[output]
force_sample_rate = "50 MHz"
frame_interval = "100 ns"
checkpoint_interval = "1 us"
)");
  EXPECT_DOUBLE_EQ(*c.run.end_time, 2e-6);
  EXPECT_DOUBLE_EQ(c.solver.smoothing_factor, 1.5);
  EXPECT_DOUBLE_EQ(c.workpiece.size.x, 12e-6);
  EXPECT_DOUBLE_EQ(c.workpiece.size.y, 12e-6);
  EXPECT_DOUBLE_EQ(c.workpiece.size.z, 12e-6);
  EXPECT_DOUBLE_EQ(c.workpiece.spacing, 0.5e-6);
  EXPECT_DOUBLE_EQ(c.workpiece.initial_velocity.x, 5e-3);
  EXPECT_DOUBLE_EQ(c.workpiece.initial_velocity.z, -1.0);
  EXPECT_DOUBLE_EQ(c.grains.front().speed, 40.0);
  EXPECT_DOUBLE_EQ(c.grains.front().depth_of_cut, 5e-6);
  EXPECT_DOUBLE_EQ(c.grains.front().inclination, pi / 180.0);
  EXPECT_EQ(c.grains.front().direction, (Vec3{1, 0, 0}));  // normalised
  EXPECT_DOUBLE_EQ(c.output.force_sample_rate, 50e6);
  EXPECT_DOUBLE_EQ(c.output.frame_interval, 100e-9);
  EXPECT_DOUBLE_EQ(*c.output.checkpoint_interval, 1e-6);
  // Material parameters are kept as written, for the material registry to check.
  const std::vector<std::pair<std::string, std::string>> expected{
      {"D2", "1"}, {"FS", "0.3"}, {"G", "170 GPa"}};
  EXPECT_EQ(c.materials[0].overrides, expected);
}

TEST(CaseReader, FibreOrientations) {
  const auto axis_of = [](const std::string& orientation) {
    const setup::Case c = read(minimal + "[workpiece.fibers]\nmaterial = \"m\"\ndiameter = \"3 um\"\n"
                                         "pitch = \"5 um\"\norientation = " +
                               orientation + "\n");
    return *c.workpiece.fibers;
  };
  EXPECT_EQ(axis_of("\"normal\"").axis, (Vec3{0, 0, 1}));
  EXPECT_EQ(axis_of("\"normal\"").orientation, setup::FiberOrientation::normal);
  EXPECT_EQ(axis_of("\"longitudinal\"").axis, (Vec3{1, 0, 0}));
  const setup::FiberSettings v = axis_of("[1, 1, 0]");
  EXPECT_EQ(v.orientation, setup::FiberOrientation::vector);
  EXPECT_NEAR(v.axis.x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(v.axis.y, std::sqrt(0.5), 1e-15);
  EXPECT_EQ(v.axis.z, 0.0);
}

TEST(CaseReader, DemoTextIsCasesDemoToml) {
  std::ifstream in(std::string(SCRIBESPH_SOURCE_DIR) + "/cases/demo.toml", std::ios::binary);
  ASSERT_TRUE(in) << "cannot open cases/demo.toml";
  std::ostringstream file;
  file << in.rdbuf();
  EXPECT_EQ(file.str(), std::string(io::builtin_demo_case_text()));
}

TEST(CaseReader, DemoIsTheReducedPaperCase) {
  const setup::Case c = io::load_case({}, {});
  EXPECT_EQ(c.source, io::builtin_demo_source);
  expect_vec_eq(c.workpiece.size, {40e-6, 30e-6, 20e-6});
  EXPECT_DOUBLE_EQ(c.workpiece.spacing, 2e-6);
  ASSERT_TRUE(c.workpiece.fibers);
  EXPECT_EQ(c.workpiece.fibers->orientation, setup::FiberOrientation::transversal);
  ASSERT_EQ(c.grains.size(), 1u);
  EXPECT_EQ(std::get<geometry::shapes::Tetra::Parameters>(c.grains.front().shape).preset, "paper_20ms");
  EXPECT_DOUBLE_EQ(c.grains.front().depth_of_cut, 6e-6);
  EXPECT_DOUBLE_EQ(c.grains.front().speed, 20.0);
  EXPECT_DOUBLE_EQ(*c.run.travel, 30e-6);
  ASSERT_EQ(c.materials.size(), 2u);
  EXPECT_EQ(c.materials[0].name, "fiber");
  EXPECT_EQ(c.materials[0].preset, "sic_fiber");
  EXPECT_EQ(c.materials[1].preset, "sic_matrix");
}

// ---- --set -----------------------------------------------------------------------------------

TEST(CaseOverrides, ValuesParseAsTomlOrAsStrings) {
  const std::string with_grain = minimal + "[tool]\npreset = \"paper_20ms\"\ndepth_of_cut = \"5 um\"\n";
  EXPECT_DOUBLE_EQ(read(with_grain, {"tool.depth_of_cut=\"6 um\""}).grains.front().depth_of_cut, 6e-6);
  EXPECT_DOUBLE_EQ(read(with_grain, {"tool.depth_of_cut=7um"}).grains.front().depth_of_cut, 7e-6);
  EXPECT_DOUBLE_EQ(read(with_grain, {"tool.depth_of_cut=8 um"}).grains.front().depth_of_cut, 8e-6);
  EXPECT_DOUBLE_EQ(read(with_grain, {"tool.depth_of_cut=4e-6"}).grains.front().depth_of_cut, 4e-6);
  EXPECT_DOUBLE_EQ(read(with_grain, {"tool.speed=40"}).grains.front().speed, 40.0);
  EXPECT_EQ(read(with_grain, {"tool.direction=[2, 0, 0]"}).grains.front().direction, (Vec3{1, 0, 0}));
  EXPECT_EQ(read(with_grain, {"tool.direction=[1.0, 0.0, 0.0]"}).grains.front().direction, (Vec3{1, 0, 0}));
  // Later overrides win.
  EXPECT_DOUBLE_EQ(read(with_grain, {"tool.speed=40", "tool.speed=\"30 m/s\""}).grains.front().speed, 30.0);
}

TEST(CaseOverrides, CreatesKeysAndTables) {
  const setup::Case c =
      read(minimal, {"tool.preset=paper_40ms", "tool.depth_of_cut=3um", "tool.inclination=\"2 deg\"",
                     "solver.kernel=cubic_spline", "workpiece.fibers.material=m",
                     "workpiece.fibers.diameter=\"3 um\"", "workpiece.fibers.pitch=\"4 um\"",
                     "workpiece.fibers.orientation=normal", "materials.m.FS=0.3",
                     "materials.m.density=\"3163 kg/m^3\"", "output.probes=[[\"1 um\", 0, \"-1 um\"]]"});
  ASSERT_EQ(c.grains.size(), 1u);
  EXPECT_EQ(std::get<geometry::shapes::Tetra::Parameters>(c.grains.front().shape).preset, "paper_40ms");
  EXPECT_DOUBLE_EQ(c.grains.front().inclination, 2 * pi / 180.0);
  EXPECT_EQ(c.solver.kernel, setup::KernelKind::cubic_spline);
  ASSERT_TRUE(c.workpiece.fibers);
  EXPECT_EQ(c.workpiece.fibers->orientation, setup::FiberOrientation::normal);
  EXPECT_DOUBLE_EQ(c.workpiece.fibers->pitch, 4e-6);
  const std::vector<std::pair<std::string, std::string>> expected{{"FS", "0.3"},
                                                                  {"density", "3163 kg/m^3"}};
  EXPECT_EQ(c.materials[0].overrides, expected);
  ASSERT_EQ(c.output.probes.size(), 1u);
  expect_vec_eq(c.output.probes[0], {1e-6, 0, -1e-6});
}

TEST(CaseOverrides, IndexIntoArrays) {
  const std::string text = minimal + R"(
[[workpiece.velocity_region]]
min = [0, "-5 um", "-10 um"]
max = ["2 um", "5 um", 0]
velocity = [1, 0, 0]
[[workpiece.velocity_region]]
min = ["8 um", "-5 um", "-10 um"]
max = ["10 um", "5 um", 0]
velocity = [-1, 0, 0]
[output]
probes = [["1 um", 0, "-1 um"], ["2 um", 0, "-2 um"]]
)";
  const setup::Case c = read(text, {"workpiece.velocity_region[1].velocity=[-3, 0, 0]",
                                    "output.probes[1]=[\"5 um\", 0, \"-5 um\"]",
                                    "output.probes[0][2]=\"-3 um\"", "workpiece.size[2]=\"11 um\""});
  EXPECT_EQ(c.workpiece.velocity_regions[0].velocity, (Vec3{1, 0, 0}));
  EXPECT_EQ(c.workpiece.velocity_regions[1].velocity, (Vec3{-3, 0, 0}));
  expect_vec_eq(c.output.probes[0], {1e-6, 0, -3e-6});
  expect_vec_eq(c.output.probes[1], {5e-6, 0, -5e-6});
  EXPECT_DOUBLE_EQ(c.workpiece.size.z, 11e-6);
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets,
                     const std::string& source = "bad.toml") {
  try {
    read(text, sets, source);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CaseOverrides, BadOverridesAreInputErrors) {
  struct Bad {
    std::string set, fragment;
  };
  const std::vector<Bad> table{
      {"tool.speed", "expected section.key=value"},
      {"tool.speed=", "no value"},
      {"=5", "not a dotted key path"},
      {"run..end_time=1", "not a dotted key path"},
      {"run.end_time.x=1", "is a string, not a table"},
      {"output.probes[0]=1", "does not exist"},
      {"workpiece.size[3]=1", "index 3 is out of range"},
      {"workpiece.spacing[0]=1", "not an array"},
      {"workpiece.size[x]=1", "not an array index"},
  };
  for (const Bad& b : table) {
    const std::string m = error_of(minimal, {b.set});
    EXPECT_NE(m.find("bad.toml: --set " + b.set + ":"), std::string::npos) << b.set << " -> " << m;
    EXPECT_NE(m.find(b.fragment), std::string::npos) << b.set << " -> " << m;
  }
}

TEST(CaseOverrides, ErrorsInOverriddenValuesNameTheSetArgument) {
  const std::string m = error_of(minimal + "[tool]\npreset = \"paper_20ms\"\ndepth_of_cut = \"5 um\"\n",
                                 {"tool.speed=20 GPa"});
  EXPECT_EQ(m, "bad.toml: --set tool.speed=20 GPa: tool.speed: '20 GPa' is a pressure, but a speed is "
               "expected (in m/s)");
  const std::string unknown = error_of(minimal, {"solver.cfll=0.2"});
  EXPECT_NE(unknown.find("bad.toml: --set solver.cfll=0.2: solver.cfll: unknown key"), std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("did you mean 'cfl'"), std::string::npos) << unknown;
}

// ---- The resolved case --------------------------------------------------------------------------

void expect_round_trip(const setup::Case& c) {
  const std::string text = io::write_resolved_case(c);
  setup::Case again;
  try {
    again = read(text, {}, c.source);
  } catch (const InputError& e) {
    FAIL() << e.what() << "\n" << text;
  }
  EXPECT_TRUE(again == c) << text;
  EXPECT_EQ(io::write_resolved_case(again), text);
  EXPECT_EQ(text.rfind("# ", 0), 0u) << "starts with a header comment";
}

TEST(ResolvedCase, RoundTripsEveryFeature) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("scribesph_case_reader_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "grain.stl") << "solid grain\nendsolid grain\n"; }
  const std::string text = R"(
[run]
end_time = "3.3 us"
travel = "60 um"
[solver]
kernel = "cubic_spline"
smoothing_factor = 1.2
cfl = 0.25
failure = "fluid"
viscosity_alpha = 0.8
viscosity_beta = 1.6
artificial_stress = 0.1
neighbour_skin = 0.15
max_speed_factor = 2
[workpiece]
size = ["119 um", "120 um", "68 um"]
spacing = "0.67 um"
material = "matrix"
fixed = []
initial_velocity = [0.1, 0, -0.3]
[[workpiece.velocity_region]]
min = ["0 um", "-60 um", "-68 um"]
max = ["5 um", "60 um", "0 um"]
velocity = [1.0, 0, 0]
[workpiece.fibers]
material = "fiber"
diameter = "15 um"
pitch = "17 um"
orientation = [0.3, 0.7, 0.1]
packing = "hexagonal"
offset = ["1 um", "-0.3 um"]
[workpiece.porosity]
volume_fraction = 0.07
pore_diameter = "2.5 um"
seed = 42
location = "interface"
[workpiece.grading]
levels = 3
fine_min = ["0 um", "-20 um", "-20 um"]
fine_max = ["70 um", "20 um", "0 um"]
margin = "2 um"
layers = 3
[materials.matrix]
model = "jh2"
preset = "sic_matrix"
FS = 0.3
G = "170 GPa"
K3 = 0
[materials."fibre phase"]
model = "elastic"
density = 2370.5
[materials.fiber]
model = "jh2"
preset = "sic_fiber"
[tool]
shape = "stl"
file = "grain.stl"
scale = "1 um"
rotation = ["90 deg", "-12.5 deg", 0.1]
depth_of_cut = "15 um"
start_gap = "2.5 um"
speed = "40 m/s"
direction = [1, 0.1, 0]
start = ["-3 um", "1 um", "-15 um"]
friction = 0.2
inclination = "0.5 deg"
stiffness_scale = 3
[output]
directory = "results/every feature"
force_sample_rate = "100 MHz"
frame_interval = "0.5 us"
checkpoint_interval = "1 us"
probes = [["50 um", "0 um", "-10 um"], ["60 um", "1 um", "-1 um"]]
)";
  const setup::Case c = read(text, {}, (dir / "case.toml").string());
  const auto& stl = std::get<geometry::shapes::Stl::Parameters>(c.grains.front().shape);
  EXPECT_EQ(stl.file, (dir / "grain.stl").string());
  EXPECT_DOUBLE_EQ(stl.rotation_deg.x, 90.0);
  EXPECT_DOUBLE_EQ(stl.rotation_deg.y, -12.5);
  EXPECT_DOUBLE_EQ(stl.rotation_deg.z, 0.1 * 180.0 / pi);
  EXPECT_TRUE(c.workpiece.fixed.empty());
  expect_round_trip(c);
  std::filesystem::remove_all(dir);
}

// [workpiece.grading] (docs/grading.md): its keys, and --set on a case without the table.
TEST(CaseReader, GradingKeys) {
  const setup::Case c = read(minimal + R"(
[workpiece.grading]
levels = 2
fine_min = ["0 um", "-2 um", "-3 um"]
fine_max = ["6 um", "2 um", "0 um"]
margin = "1.5 um"
layers = 3
)");
  ASSERT_TRUE(c.workpiece.grading);
  const setup::GradingSettings& g = *c.workpiece.grading;
  EXPECT_EQ(g.levels, 2);
  EXPECT_EQ(c.workpiece.levels(), 2);
  expect_vec_eq(*g.fine_min, {0.0, -2e-6, -3e-6});
  expect_vec_eq(*g.fine_max, {6e-6, 2e-6, 0.0});
  EXPECT_DOUBLE_EQ(*g.margin, 1.5e-6);
  EXPECT_EQ(g.layers, 3);
  expect_round_trip(c);

  const setup::Case set = read(minimal, {"workpiece.grading.levels=3"});
  ASSERT_TRUE(set.workpiece.grading);
  EXPECT_EQ(set.workpiece.grading->levels, 3);
  EXPECT_EQ(set.workpiece.grading->layers, 4);  // the default
  EXPECT_FALSE(set.workpiece.grading->fine_min);
  EXPECT_FALSE(set.workpiece.grading->margin);
  expect_round_trip(set);
}

TEST(ResolvedCase, RoundTripsDemoSphereAndTetraEdges) {
  expect_round_trip(io::load_case({}, {}));
  expect_round_trip(read(minimal + R"(
[tool]
shape = "sphere"
radius = "4 um"
start = ["5 um", "0 um", "1 um"]
direction = [0, 0, -1]
depth_of_cut = "1 um"
speed = "1 m/s"
hold = "1 ns"
unload = true
)"));
  expect_round_trip(read(minimal + R"(
[tool]
shape = "sphere"
radius = "4 um"
path = "arc"
wheel_radius = "1 mm"
feed = "-0.5 m/s"
inclination = "1 deg"
depth_of_cut = "1 um"
)"));
  expect_round_trip(read(minimal + R"(
[tool]
ab_length = "76.4 um"
ac = [0.318, 0.844, 0.431]
ad = [0.505, -0.634, 0.583]
edge_height = "20 um"
depth_of_cut = "3 um"
)"));
  expect_round_trip(read(minimal));
  // The indenters: the cone's angle read in degrees, written in radians, read back the same.
  const setup::Case cone = read(minimal + R"(
[tool]
shape = "cone"
cone_angle = "42.5 deg"
depth_of_cut = "3 um"
)");
  ASSERT_TRUE(std::holds_alternative<geometry::shapes::Cone::Parameters>(cone.grains.front().shape));
  EXPECT_NEAR(std::get<geometry::shapes::Cone::Parameters>(cone.grains.front().shape).cone_angle,
              42.5 * std::numbers::pi / 180.0, 1e-15);
  expect_round_trip(cone);
  for (const auto& [name, shape] :
       {std::pair<std::string, setup::GrainShapeParameters>{"berkovich", geometry::shapes::Berkovich::Parameters{}},
        std::pair<std::string, setup::GrainShapeParameters>{"vickers", geometry::shapes::Vickers::Parameters{}}}) {
    const setup::Case pyramid =
        read(minimal + "[tool]\nshape = \"" + name + "\"\ndepth_of_cut = \"3 um\"\n");
    EXPECT_EQ(pyramid.grains.front().shape, shape);
    expect_round_trip(pyramid);
  }
}

// ---- Malformed inputs ---------------------------------------------------------------------------

struct Malformed {
  std::string name;      // what is wrong
  std::string text;      // the case file
  std::string key;       // the dotted key the message must name ("" for syntax errors)
  int line;              // the line the message must give (0: none expected)
  std::string fragment;  // part of the reason
};

// minimal with one substitution (`from` -> `to`) and `extra` appended.
std::string variant(const std::string& from, const std::string& to, const std::string& extra = "") {
  std::string text = minimal;
  if (!from.empty()) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) return "variant: '" + from + "' not in the minimal case";
    text.replace(at, from.size(), to);
  }
  return text + extra;
}

// Lines of `minimal`: 2 [run], 3 end_time, 4 [workpiece], 5 size, 6 spacing, 7 material,
// 8 [materials.m], 9 model; appended text starts at line 10.
const std::string grain_head = "[tool]\npreset = \"paper_20ms\"\ndepth_of_cut = \"5 um\"\n";  // 10-12
const std::string fibers_head = "[workpiece.fibers]\nmaterial = \"m\"\ndiameter = \"3 um\"\n";  // 10-12

std::vector<Malformed> malformed_cases() {
  return {
      {"syntax error", variant("", "", "[tool\n"), "", 10, "TOML syntax error"},
      {"key defined twice", variant("spacing = \"1 um\"", "spacing = \"1 um\"\nspacing = 2"), "", 7,
       "TOML syntax error"},
      {"unterminated string", variant("material = \"m\"", "material = \"m"), "", 7, "TOML syntax error"},
      {"unknown section", variant("", "", "[solverr]\ncfl = 0.3\n"), "solverr", 10,
       "did you mean 'solver'"},
      {"top-level key that belongs in a section", "spacing = \"1 um\"\n" + minimal, "spacing", 1,
       "'spacing' is a key of [workpiece]"},
      {"unknown key, close", variant("spacing =", "spacng ="), "workpiece.spacng", 6,
       "did you mean 'spacing'"},
      {"key in the wrong section", variant("material = \"m\"", "material = \"m\"\ncfl = 0.3"),
       "workpiece.cfl", 8, "is a key of [solver]"},
      {"section that is a value", "run = 5\n" + variant("[run]\nend_time = \"1 us\"\n", ""), "run", 1,
       "expected a table"},
      {"wrong type", variant("spacing = \"1 um\"", "spacing = true"), "workpiece.spacing", 6,
       "expected a length"},
      {"wrong unit dimension", variant("", "", grain_head + "speed = \"20 GPa\"\n"), "tool.speed", 13,
       "is a pressure, but a speed is expected"},
      {"unknown unit", variant("\"1 um\"", "\"1 parsec\""), "workpiece.spacing", 6, "unknown unit"},
      {"not a number", variant("\"1 um\"", "\"one um\""), "workpiece.spacing", 6, "not a number"},
      {"not finite", variant("", "", "[solver]\ncfl = nan\n"), "solver.cfl", 11, "finite"},
      {"negative size", variant("[\"10 um\", \"10 um\"", "[\"-10 um\", \"10 um\""), "workpiece.size[0]", 5,
       "greater than zero"},
      {"zero spacing", variant("spacing = \"1 um\"", "spacing = 0"), "workpiece.spacing", 6,
       "greater than zero"},
      {"spacing larger than block", variant("spacing = \"1 um\"", "spacing = \"11 um\""),
       "workpiece.spacing", 6, "larger than the block"},
      {"bad vector length", variant("material = \"m\"", "material = \"m\"\ninitial_velocity = [1, 0]"),
       "workpiece.initial_velocity", 8, "expected 3 values"},
      {"cfl zero", variant("", "", "[solver]\ncfl = 0\n"), "solver.cfl", 11, "must be in (0, 1]"},
      {"cfl two", variant("", "", "[solver]\ncfl = 2\n"), "solver.cfl", 11, "must be in (0, 1]"},
      {"smoothing factor", variant("", "", "[solver]\nsmoothing_factor = 0.5\n"),
       "solver.smoothing_factor", 11, "must be in [1, 3]"},
      {"unknown kernel", variant("", "", "[solver]\nkernel = \"wendland_c4\"\n"), "solver.kernel", 11,
       "did you mean 'wendland_c2'"},
      {"unknown failure mode", variant("", "", "[solver]\nfailure = \"vanish\"\n"), "solver.failure", 11,
       "unknown failure mode 'vanish'"},
      {"unknown face", variant("material = \"m\"", "material = \"m\"\nfixed = [\"bottom\", \"frnt\"]"),
       "workpiece.fixed[1]", 8, "did you mean 'front'"},
      {"faces not a list", variant("material = \"m\"", "material = \"m\"\nfixed = \"bottom\""),
       "workpiece.fixed", 8, "expected an array of face names"},
      {"missing workpiece.material", variant("material = \"m\"\n", ""), "workpiece.material", 4,
       "missing"},
      {"no workpiece", "[run]\nend_time = 1e-6\n[materials.m]\nmodel = \"elastic\"\n", "workpiece.material",
       0, "no [workpiece]"},
      {"material not defined", variant("material = \"m\"", "material = \"mm\""), "workpiece.material", 7,
       "not defined under [materials]; did you mean 'm'"},
      {"no materials at all", variant("[materials.m]\nmodel = \"elastic\"\n", ""), "workpiece.material", 7,
       "no [materials] section"},
      {"material without model", variant("model = \"elastic\"", "preset = \"x\""), "materials.m.model", 8,
       "missing"},
      {"material parameter not a scalar", variant("", "", "E = [1, 2]\n"), "materials.m.E", 10,
       "a material parameter is a number"},
      {"material not a table", variant("[materials.m]\nmodel = \"elastic\"\n", "[materials]\nm = 5\n"),
       "materials.m", 9, "expected a table"},
      {"velocity region outside block",
       variant("", "", "[[workpiece.velocity_region]]\nmin = [0, 0, \"-5 um\"]\nmax = [\"20 um\", "
                       "\"5 um\", 0]\nvelocity = [1, 0, 0]\n"),
       "workpiece.velocity_region[0].max", 12, "outside the block"},
      {"velocity region inverted",
       variant("", "", "[[workpiece.velocity_region]]\nmin = [\"2 um\", 0, \"-5 um\"]\nmax = [\"1 um\", "
                       "\"5 um\", 0]\nvelocity = [1, 0, 0]\n"),
       "workpiece.velocity_region[0].max", 12, "greater than min"},
      {"velocity region without velocity",
       variant("", "", "[[workpiece.velocity_region]]\nmin = [0, 0, \"-5 um\"]\nmax = [\"1 um\", \"5 um\", 0]\n"),
       "workpiece.velocity_region[0].velocity", 10, "missing"},
      {"probe outside block", variant("", "", "[output]\nprobes = [[\"50 um\", 0, \"-1 um\"]]\n"),
       "output.probes[0]", 11, "outside the block"},
      {"probes not a list of points", variant("", "", "[output]\nprobes = [\"5 um\", 0, \"-1 um\"]\n"),
       "output.probes[0]", 11, "expected a point"},
      {"zero frame interval", variant("", "", "[output]\nframe_interval = 0\n"), "output.frame_interval",
       11, "greater than zero"},
      {"empty output directory", variant("", "", "[output]\ndirectory = \"\"\n"), "output.directory", 11,
       "must not be empty"},
      {"unknown fibre orientation", variant("", "", fibers_head + "pitch = \"5 um\"\norientation = \"diagonal\"\n"),
       "workpiece.fibers.orientation", 14, "unknown fibre orientation 'diagonal'"},
      {"zero fibre axis", variant("", "", fibers_head + "pitch = \"5 um\"\norientation = [0, 0, 0]\n"),
       "workpiece.fibers.orientation", 14, "vector is zero"},
      {"fibre material undefined", variant("", "", "[workpiece.fibers]\nmaterial = \"fibre\"\n"),
       "workpiece.fibers.material", 11, "not defined under [materials]"},
      {"fibres overlap", variant("", "", fibers_head + "pitch = \"2 um\"\n"), "workpiece.fibers.diameter",
       12, "must not exceed the pitch"},
      {"fibres thinner than spacing",
       variant("", "", "[workpiece.fibers]\nmaterial = \"m\"\ndiameter = \"0.5 um\"\npitch = \"5 um\"\n"),
       "workpiece.fibers.diameter", 12, "cannot be resolved"},
      {"unknown packing", variant("", "", fibers_head + "pitch = \"5 um\"\npacking = \"cubic\"\n"),
       "workpiece.fibers.packing", 14, "unknown fibre packing"},
      {"bad porosity fraction", variant("", "", "[workpiece.porosity]\nvolume_fraction = 5\n"),
       "workpiece.porosity.volume_fraction", 11, "must be in [0, 1)"},
      {"porosity seed not an integer", variant("", "", "[workpiece.porosity]\nseed = \"7\"\n"),
       "workpiece.porosity.seed", 11, "expected an integer"},
      {"grading levels zero", variant("", "", "[workpiece.grading]\nlevels = 0\n"), "workpiece.grading.levels", 11,
       "must be in [1, 16]"},
      {"grading levels not an integer", variant("", "", "[workpiece.grading]\nlevels = 2.0\n"),
       "workpiece.grading.levels", 11, "expected an integer"},
      {"grading too many levels", variant("", "", "[workpiece.grading]\nlevels = 5\n"), "workpiece.grading.levels",
       11, "coarsest cubes 1.6e-05 m across, more than the block's thinnest side 1e-05 m"},
      {"grading layers one", variant("", "", "[workpiece.grading]\nlayers = 1\n"), "workpiece.grading.layers", 11,
       "must be in [2, 1000]"},
      {"grading fine box half given", variant("", "", "[workpiece.grading]\nfine_min = [0, 0, \"-2 um\"]\n"),
       "workpiece.grading.fine_max", 10, "needs both fine_min and fine_max"},
      {"grading fine box inverted",
       variant("", "", "[workpiece.grading]\nfine_min = [\"5 um\", 0, \"-2 um\"]\nfine_max = [\"1 um\", "
                       "\"2 um\", 0]\n"),
       "workpiece.grading.fine_max", 12, "greater than fine_min"},
      {"grading fine box outside",
       variant("", "", "[workpiece.grading]\nfine_min = [0, 0, \"-2 um\"]\nfine_max = [\"12 um\", "
                       "\"2 um\", 0]\n"),
       "workpiece.grading.fine_max", 12, "outside the block"},
      {"grading margin below h", variant("", "", "[workpiece.grading]\nmargin = \"1 um\"\n"),
       "workpiece.grading.margin", 11, "less than one smoothing length of the fine level (1.3e-06 m"},
      {"interface pores without fibres", variant("", "", "[workpiece.porosity]\nlocation = \"interface\"\n"),
       "workpiece.porosity.location", 11, "need [workpiece.fibers]"},
      {"neither end_time nor travel", variant("end_time = \"1 us\"\n", ""), "run.end_time", 2, "the run has no end"},
      {"no run section", variant("[run]\nend_time = \"1 us\"\n", ""), "run.end_time", 0, "the run has no end"},
      {"negative end time", variant("\"1 us\"", "\"-1 us\""), "run.end_time", 3, "greater than zero"},
      {"travel without grain", variant("end_time = \"1 us\"", "travel = \"5 um\""), "run.travel", 3,
       "no [tool]"},
      {"unknown grain shape", variant("", "", "[tool]\nshape = \"cylinder\"\n"), "tool.shape", 11,
       "unknown grain shape 'cylinder'"},
      {"cone angle of 90 deg", variant("", "", "[tool]\nshape = \"cone\"\ncone_angle = \"90 deg\"\n"),
       "tool.cone_angle", 12, "between 0 deg and 90 deg, got 90 deg"},
      {"negative cone angle", variant("", "", "[tool]\nshape = \"cone\"\ncone_angle = -0.1\n"),
       "tool.cone_angle", 12, "between 0 deg and 90 deg"},
      {"cone angle on a pyramid", variant("", "", "[tool]\nshape = \"vickers\"\ncone_angle = \"60 deg\"\n"),
       "tool.cone_angle", 12, "applies only to shape = \"cone\""},
      {"key of another shape", variant("", "", grain_head + "radius = \"5 um\"\n"), "tool.radius", 13,
       "applies only to shape = \"sphere\""},
      {"tetra without geometry", variant("", "", "[tool]\ndepth_of_cut = \"5 um\"\n"), "tool.ab_length", 10,
       "missing"},
      {"unknown grain preset", variant("", "", "[tool]\npreset = \"paper_30ms\"\n"), "tool.preset", 11,
       "did you mean"},
      {"edge pointing down", variant("", "", grain_head + "ac = [0.3, 0.8, -0.4]\n"), "tool.ac", 13,
       "must rise from A"},
      {"stl file missing", variant("", "", "[tool]\nshape = \"stl\"\nfile = \"no_such.stl\"\n"), "tool.file",
       12, "cannot find the STL file"},
      {"zero direction", variant("", "", grain_head + "direction = [0, 0, 0]\n"), "tool.direction", 13,
       "vector is zero"},
      {"negative friction", variant("", "", grain_head + "friction = -0.1\n"), "tool.friction", 13,
       "must not be negative"},
      {"grain deeper than block", variant("", "", "[tool]\npreset = \"paper_20ms\"\ndepth_of_cut = \"12 um\"\n"),
       "tool.depth_of_cut", 12, "through the whole block"},
      {"grain starts inside block", variant("", "", grain_head + "start = [\"5 um\", 0, \"-5 um\"]\n"),
       "tool.start", 13, "inside the block"},
      {"grain path misses block", variant("", "", grain_head + "direction = [-1, 0, 0]\n"), "tool.direction",
       13, "never reaches the block"},
      {"inclination too steep", variant("", "", grain_head + "inclination = \"90 deg\"\n"), "tool.inclination",
       13, "must be between -90 deg and 90 deg"},
  };
}

TEST(CaseReader, MalformedInputsAreRefusedClearly) {
  const std::vector<Malformed> cases = malformed_cases();
  ASSERT_GE(cases.size(), 30u);
  for (const Malformed& m : cases) {
    const std::string message = error_of(m.text, {});
    SCOPED_TRACE(m.name + ": " + message);
    EXPECT_EQ(message.rfind("bad.toml", 0), 0u) << "names the file first";
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    if (m.line > 0) {
      EXPECT_EQ(message.rfind("bad.toml:" + std::to_string(m.line) + ":", 0), 0u) << "line " << m.line;
    } else {
      EXPECT_EQ(message.rfind("bad.toml: ", 0), 0u) << "no line";
    }
    if (!m.key.empty()) {
      EXPECT_NE(message.find(" " + m.key + ": "), std::string::npos) << m.key;
    }
    EXPECT_NE(message.find(m.fragment), std::string::npos) << m.fragment;
  }
}

TEST(CaseReader, UnreadableFile) {
  try {
    io::load_case_table("/nonexistent/folder/case.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/case.toml: cannot read"), std::string::npos)
        << e.what();
  }
}

TEST(CaseReader, LoadsFilesWithLineNumbers) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("scribesph_bad_" + std::to_string(::getpid()) + ".toml");
  { std::ofstream(file) << variant("spacing =", "spacng ="); }
  try {
    io::load_case(file, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":6: workpiece.spacng: unknown key 'spacng'; did you mean 'spacing'?");
  }
  std::filesystem::remove(file);
}

TEST(CaseReader, ExamplesInTheDocumentationAreValid) {
  std::ifstream in(std::string(SCRIBESPH_SOURCE_DIR) + "/docs/case-file.md");
  ASSERT_TRUE(in) << "cannot open docs/case-file.md";
  std::string line, block;
  bool inside = false;
  int examples = 0;
  while (std::getline(in, line)) {
    if (!inside && line == "```toml") {
      inside = true;
      block.clear();
    } else if (inside && line == "```") {
      inside = false;
      ++examples;
      EXPECT_NO_THROW(read(block, {}, "docs/case-file.md")) << block;
    } else if (inside) {
      block += line + "\n";
    }
  }
  EXPECT_GE(examples, 2);
}

}  // namespace

namespace {
// load_case creates each material once, so that an inconsistent parameter is reported at its line
// (read_case alone leaves that to the model set-up, which has no lines).
TEST(CaseReader, LoadCaseChecksMaterialParametersAtTheirLine) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("scribesph_mat_" + std::to_string(::getpid()) + ".toml");
  auto error_of_file = [&](const std::string& text, const std::vector<std::string>& sets) {
    { std::ofstream(file) << text; }
    try {
      io::load_case(file, sets);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string elastic = variant("model = \"elastic\"", "model = \"elastic\"\ndensity = 3000\n"
                                      "youngs_modulus = \"200 GPa\"\npoisson_ratio = 0.7");
  EXPECT_EQ(error_of_file(elastic, {}),
            file.string() + ":12: materials.m.poisson_ratio: must lie in (-1, 0.5), got 0.7");
  // From a preset, the material's table gives the line; from --set, the argument is named.
  const std::string jh2 = variant("model = \"elastic\"", "model = \"jh2\"\npreset = \"sic_matrix\"");
  EXPECT_EQ(error_of_file(jh2, {}), "no error");
  const std::string m = error_of_file(jh2, {"materials.m.PHEL=\"20 GPa\""});
  EXPECT_EQ(m.rfind(file.string() + ": --set materials.m.PHEL=\"20 GPa\": materials.m.PHEL: must be < HEL", 0), 0u)
      << m;
  std::filesystem::remove(file);
}
}  // namespace
