// Several grains in one case ([[tools]], docs/grinding.md "Several grains"): each table reads as a
// [tool] table, the list keeps the file's order, the resolved case writes it back as [[tools]] and
// reads back to an equal Case, --set reaches a grain by its index, and the mistakes are refused
// naming the file, the grain's table (tools[k], k from 0 as --set's paths) and the key.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/case_reader.hpp"
#include "setup/build.hpp"
#include "setup/grain.hpp"

namespace {
using scribesph::InputError;
namespace io = scribesph::io;
namespace setup = scribesph::setup;

setup::Case read(const std::string& text, const std::vector<std::string>& sets = {}) {
  toml::table table = io::parse_case_text(text, "tools.toml");
  io::apply_overrides(table, sets, "tools.toml");
  return io::read_case(table, "tools.toml");
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    read(text, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string block = R"(
[run]
travel = "10 um"
[workpiece]
size = ["20 um", "24 um", "8 um"]
spacing = "1 um"
material = "m"
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "300 GPa"
poisson_ratio = 0.2
)";

const std::string two_spheres = block + R"(
[[tools]]
shape = "sphere"
radius = "3 um"
start = ["-1 um", "-7 um", "-1 um"]
speed = "50 m/s"
[[tools]]
shape = "tetra"
preset = "paper_20ms"
start = ["-1 um", "7 um", "-1.5 um"]
speed = "40 m/s"
friction = 0.1
)";

TEST(CaseTools, ListOfGrainsInTheFilesOrder) {
  const setup::Case c = read(two_spheres);
  ASSERT_EQ(c.grains.size(), 2u);
  EXPECT_TRUE(c.grain_list);
  EXPECT_EQ(c.first_grain(), &c.grains[0]);
  EXPECT_EQ(scribesph::geometry::GrainShapes::name(c.grains[0].shape), "sphere");
  EXPECT_EQ(scribesph::geometry::GrainShapes::name(c.grains[1].shape), "tetra");
  EXPECT_DOUBLE_EQ(c.grains[0].speed, 50.0);
  EXPECT_DOUBLE_EQ(c.grains[1].speed, 40.0);
  EXPECT_DOUBLE_EQ(c.grains[0].friction, 0.35);  // the [tool] default
  EXPECT_DOUBLE_EQ(c.grains[1].friction, 0.1);
  EXPECT_DOUBLE_EQ(c.grains[1].start->y, 7e-6);
  EXPECT_EQ(c.grain_table(1), "tools[1]");
}

TEST(CaseTools, OneToolTableIsOneGrainNamedTool) {
  const setup::Case c = read(block + "[tool]\nshape = \"sphere\"\nradius = \"3 um\"\ndepth_of_cut = \"1 um\"\n");
  ASSERT_EQ(c.grains.size(), 1u);
  EXPECT_FALSE(c.grain_list);
  EXPECT_EQ(c.grain_table(0), "tool");
  const setup::Case none = read(R"(
[run]
end_time = "1 us"
[workpiece]
size = ["10 um", "10 um", "10 um"]
spacing = "1 um"
material = "m"
[materials.m]
model = "elastic"
)");
  EXPECT_TRUE(none.grains.empty());
  EXPECT_EQ(none.first_grain(), nullptr);
}

TEST(CaseTools, ResolvedCaseWritesTheListBackAndReadsEqual) {
  const setup::Case c = read(two_spheres);
  const std::string text = io::write_resolved_case(c);
  EXPECT_NE(text.find("[[tools]]"), std::string::npos);
  EXPECT_EQ(text.find("[tool]"), std::string::npos);
  const setup::Case again = read(text);
  EXPECT_TRUE(again == c) << text;
  EXPECT_EQ(io::write_resolved_case(again), text);
}

TEST(CaseTools, SetReachesOneGrainByItsIndex) {
  const setup::Case c = read(two_spheres, {"tools[1].speed=\"30 m/s\""});
  EXPECT_DOUBLE_EQ(c.grains[0].speed, 50.0);
  EXPECT_DOUBLE_EQ(c.grains[1].speed, 30.0);
}

TEST(CaseTools, MistakesNameTheGrainsTableAndKey) {
  // A key of the second grain out of range, an unknown key, a shape key on another shape.
  std::string m = error_of(two_spheres, {"tools[1].friction=-1"});
  EXPECT_EQ(m.rfind("tools.toml", 0), 0u) << m;
  EXPECT_NE(m.find("tools[1].friction"), std::string::npos) << m;
  m = error_of(two_spheres, {"tools[0].sped=3"});
  EXPECT_NE(m.find("tools[0].sped"), std::string::npos) << m;
  EXPECT_NE(m.find("speed"), std::string::npos) << m;  // the suggestion
  m = error_of(two_spheres, {"tools[1].radius=\"2 um\""});
  EXPECT_NE(m.find("tools[1].radius"), std::string::npos) << m;
  // A placement that never reaches the block, found by the reader.
  m = error_of(two_spheres, {"tools[1].start=[\"-1 um\", \"40 um\", \"-1 um\"]"});
  EXPECT_NE(m.find("tools[1].start"), std::string::npos) << m;
  EXPECT_NE(m.find("never reaches the block"), std::string::npos) << m;
}

TEST(CaseTools, ToolAndToolsTogetherOrNotTablesAreRefused) {
  std::string m = error_of(two_spheres + "[tool]\nshape = \"sphere\"\nradius = \"3 um\"\ndepth_of_cut = \"1 um\"\n");
  EXPECT_NE(m.find("tools"), std::string::npos) << m;
  EXPECT_NE(m.find("not both"), std::string::npos) << m;
  m = error_of("tools = [1, 2]\n" + block);
  EXPECT_NE(m.find("tools: expected an array of tables"), std::string::npos) << m;
  m = error_of("tools = []\n" + block);
  EXPECT_NE(m.find("expected an array of tables"), std::string::npos) << m;
}

TEST(CaseTools, SetUpErrorsNameTheGrainsTable) {
  // The set-up's own checks (the path against the block) name tools[k] like the reader's.
  setup::Case c = read(two_spheres);
  c.grains[1].speed = -1.0;  // past the reader's range check: the set-up's message
  const scribesph::setup::Workpiece w = scribesph::setup::build_workpiece(c);
  try {
    setup::build_grain(c, 1, w);
    FAIL() << "a negative speed was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("tools.toml: tools[1].speed"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(setup::build_grain(c, 0, w));
}

}  // namespace
