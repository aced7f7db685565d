// The case schema (io/case_schema.hpp) is what the reader, the writer and the reference page use:
// - the committed docs/case-file.md carries exactly the tables generated from it;
// - the defaults the page shows are the settings structs' defaults (setup/case.hpp), key by key;
// - every key with a range is range-checked by the reader, with the key named (a key added to the
//   schema but read past it fails here);
// - every key of a section is accepted by the reader (no key in the schema that the reader refuses).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/case_reader.hpp"
#include "io/case_schema.hpp"

namespace {
using scribesph::InputError;
namespace io = scribesph::io;
namespace schema = scribesph::io::schema;
namespace setup = scribesph::setup;
namespace geometry = scribesph::geometry;
namespace shapes = scribesph::geometry::shapes;
namespace units = scribesph::units;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CaseSchema, TheReferencePageCarriesTheGeneratedTables) {
  const std::string path = std::string(SCRIBESPH_SOURCE_DIR) + "/docs/case-file.md";
  const std::string page = read_file(path);
  ASSERT_FALSE(page.empty()) << path;
  const std::string generated = schema::with_generated_tables(page, path);
  std::size_t line = 1, at = 0;
  while (at < page.size() && at < generated.size() && page[at] == generated[at]) line += page[at++] == '\n';
  EXPECT_TRUE(generated == page) << "docs/case-file.md:" << line
                                 << ": differs from the schema; run 'scribesph schema --update docs/case-file.md'";
  // A page without a section's markers, or with a stale one, is an error, not silently skipped.
  EXPECT_THROW(schema::with_generated_tables("no tables here", "x.md"), InputError);
  EXPECT_THROW(schema::with_generated_tables(page + "\n<!-- schema: nowhere -->\n<!-- /schema -->\n", "x.md"),
               InputError);
}

// The numbers of a default as the page writes it: `"1 um"`, 0.55, `[0, 0, 0]`.
std::vector<double> numbers_of(const schema::KeySpec& k) {
  std::string text(k.default_text);
  std::string cleaned;
  for (char c : text) {
    if (c != '`' && c != '"' && c != '[' && c != ']') cleaned += c;
  }
  std::vector<double> out;
  std::stringstream parts(cleaned);
  std::string part;
  while (std::getline(parts, part, ',')) out.push_back(units::parse(part, k.dimension, std::string(k.name)));
  return out;
}

TEST(CaseSchema, ThePagesDefaultsAreTheSettingsDefaults) {
  const setup::SolverSettings solver;
  const setup::WorkpieceSettings workpiece;
  const setup::FiberSettings fibers;
  const setup::PorositySettings porosity;
  const setup::GradingSettings grading;
  const setup::GrainSettings grain;
  const setup::OutputSettings output;
  const shapes::Stl::Parameters stl;
  const std::vector<std::pair<const schema::KeySpec*, std::vector<double>>> numbers{
      {&schema::solver::smoothing_factor, {solver.smoothing_factor}},
      {&schema::solver::cfl, {solver.cfl}},
      {&schema::solver::viscosity_alpha, {solver.viscosity_alpha}},
      {&schema::solver::viscosity_beta, {solver.viscosity_beta}},
      {&schema::solver::artificial_stress, {solver.artificial_stress}},
      {&schema::solver::neighbour_skin, {solver.neighbour_skin}},
      {&schema::solver::max_speed_factor, {solver.max_speed_factor}},
      {&schema::workpiece::size, {workpiece.size.x, workpiece.size.y, workpiece.size.z}},
      {&schema::workpiece::spacing, {workpiece.spacing}},
      {&schema::workpiece::initial_velocity,
       {workpiece.initial_velocity.x, workpiece.initial_velocity.y, workpiece.initial_velocity.z}},
      {&schema::fibers::diameter, {fibers.diameter}},
      {&schema::fibers::pitch, {fibers.pitch}},
      {&schema::fibers::offset, {fibers.offset[0], fibers.offset[1]}},
      {&schema::porosity::volume_fraction, {porosity.volume_fraction}},
      {&schema::porosity::pore_diameter, {porosity.pore_diameter}},
      {&schema::porosity::seed, {static_cast<double>(porosity.seed)}},
      {&schema::grading::levels, {static_cast<double>(grading.levels)}},
      {&schema::grading::layers, {static_cast<double>(grading.layers)}},
      {&schema::tool::depth_of_cut, {grain.depth_of_cut}},
      {&schema::tool::start_gap, {grain.start_gap}},
      {&schema::tool::speed, {grain.speed}},
      {&schema::tool::direction, {grain.direction.x, grain.direction.y, grain.direction.z}},
      {&schema::tool::friction, {grain.friction}},
      {&schema::tool::inclination, {grain.inclination}},
      {&schema::tool::stiffness_scale, {grain.stiffness_scale}},
      {&shapes::stl_keys::scale, {stl.scale}},
      {&shapes::stl_keys::rotation, {stl.rotation_deg.x, stl.rotation_deg.y, stl.rotation_deg.z}},
      {&shapes::sphere_keys::radius, {shapes::Sphere::Parameters{}.radius}},
      {&shapes::cone_keys::cone_angle, {shapes::Cone::Parameters{}.cone_angle}},
      {&schema::output::force_sample_rate, {output.force_sample_rate}},
      {&schema::output::frame_interval, {output.frame_interval}},
  };
  for (const auto& [k, expected] : numbers) {
    const std::vector<double> shown = numbers_of(*k);
    ASSERT_EQ(shown.size(), expected.size()) << k->name;
    for (std::size_t i = 0; i < shown.size(); ++i) EXPECT_DOUBLE_EQ(shown[i], expected[i]) << k->name;
  }
  // The words: the default is the choice the enum's default stands for.
  const std::vector<std::pair<const schema::KeySpec*, std::string_view>> words{
      {&schema::solver::kernel, schema::solver::kernels[static_cast<int>(solver.kernel)]},
      {&schema::solver::failure, schema::solver::failures[static_cast<int>(solver.failure)]},
      {&schema::fibers::packing, schema::fibers::packings[static_cast<int>(fibers.packing)]},
      {&schema::porosity::location, schema::porosity::locations[static_cast<int>(porosity.location)]},
      {&schema::tool::shape, geometry::GrainShapes::name(grain.shape)},
      {&schema::output::directory, output.directory},
  };
  for (const auto& [k, word] : words) {
    EXPECT_TRUE(k->default_text.starts_with("`\"" + std::string(word) + "\"`")) << k->name << ": " << k->default_text;
  }
  std::string faces;
  for (const std::string& f : workpiece.fixed) faces += (faces.empty() ? "" : ", ") + ("\"" + f + "\"");
  EXPECT_EQ(schema::workpiece::fixed.default_text, "`[" + faces + "]`");
}

// A case in which every section is present and valid; the grain's shape and keys are varied below.
constexpr const char* sphere_case = R"(
[run]
end_time = "10 ns"
[workpiece]
size = ["40 um", "30 um", "20 um"]
spacing = "2 um"
material = "m"
[workpiece.fibers]
material = "m"
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "400 GPa"
poisson_ratio = 0.2
[tool]
shape = "sphere"
depth_of_cut = "5 um"
)";

std::string error_of(const std::string& text, const std::vector<std::string>& sets) {
  try {
    toml::table table = io::parse_case_text(text, "s.toml");
    io::apply_overrides(table, sets, "s.toml");
    (void)io::read_case(table, "s.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The case text that carries a key of `section`: the demo, or the sphere case for sphere keys.
std::string base_for(const schema::SectionSpec& section) {
  return section.variant == "sphere" ? std::string(sphere_case) : std::string(io::builtin_demo_case_text());
}

TEST(CaseSchema, EveryRangedKeyIsCheckedByTheReaderAtItsName) {
  int checked = 0;
  for (const schema::SectionSpec& section : schema::sections) {
    if (section.path == schema::materials_path || section.variant == "stl") continue;  // stl needs a file
    for (const schema::KeySpec* k : section.keys) {
      if (k->range.bound == schema::Bound::none) continue;
      const schema::Range& r = k->range;
      const double outside = r.bound == schema::Bound::positive       ? 0.0
                             : r.bound == schema::Bound::non_negative ? -1.0
                                                                      : r.hi + 1.0;
      const std::string key = std::string(section.path) + "." + std::string(k->name);
      const std::string value = k->kind == schema::ValueKind::integer ? "-1" : fmt::format("{}", outside);
      const std::string message = error_of(base_for(section), {key + "=" + value});
      EXPECT_NE(message.find(key + ": must"), std::string::npos) << key << " = " << value << ": " << message;
      ++checked;
    }
  }
  EXPECT_GE(checked, 25);
}

TEST(CaseSchema, EveryKeyOfTheSchemaIsAcceptedByTheReader) {
  // Each key set to a valid value of its kind in turn: the reader knows it (no "unknown key").
  for (const schema::SectionSpec& section : schema::sections) {
    if (section.path == schema::materials_path || section.variant == "stl") continue;
    for (const schema::KeySpec* k : section.keys) {
      if (k->kind == schema::ValueKind::table || k->kind == schema::ValueKind::table_list) continue;
      const std::string key = std::string(section.path) + "." + std::string(k->name);
      const std::string message = error_of(base_for(section), {key + "=\"?\""});
      EXPECT_EQ(message.find("unknown key"), std::string::npos) << key << ": " << message;
    }
  }
}

}  // namespace
