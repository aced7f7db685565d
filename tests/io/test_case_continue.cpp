// [continue] (docs/grinding.md, "Between the passes"): how a continued pass starts. Absent, it is
// absent from the resolved case (so no other case's file or hash changes); set, it reads, writes
// back and reads equal; a bad value names the key; groove_offset x groove_width moves every grain's
// path along +y by exactly that much and changes nothing else of it.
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

setup::Case read(const std::string& text) { return io::read_case(io::parse_case_text(text, "pass.toml"), "pass.toml"); }

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string two_grains = R"(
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
[[tools]]
shape = "sphere"
radius = "3 um"
start = ["-1 um", "-7 um", "-1 um"]
speed = "50 m/s"
[[tools]]
shape = "tetra"
preset = "paper_20ms"
depth_of_cut = "1.5 um"
speed = "40 m/s"
)";

TEST(CaseContinue, AbsentIsTheDefaultAndIsNotWritten) {
  const setup::Case c = read(two_grains);
  EXPECT_TRUE(c.continuation.is_default());
  EXPECT_EQ(c.continuation.lateral_shift(), 0.0);
  EXPECT_EQ(io::write_resolved_case(c).find("[continue]"), std::string::npos);
}

TEST(CaseContinue, ReadsAndWritesBack) {
  const setup::Case c =
      read(two_grains + "[continue]\ngroove_offset = 0.25\ngroove_width = \"4 um\"\ndrop_debris = true\n");
  EXPECT_DOUBLE_EQ(c.continuation.groove_offset, 0.25);
  ASSERT_TRUE(c.continuation.groove_width);
  EXPECT_DOUBLE_EQ(*c.continuation.groove_width, 4e-6);
  EXPECT_TRUE(c.continuation.drop_debris);
  EXPECT_DOUBLE_EQ(c.continuation.lateral_shift(), 1e-6);
  const std::string text = io::write_resolved_case(c);
  setup::Case again = read(text);
  again.source = c.source;
  EXPECT_EQ(again, c) << text;
}

TEST(CaseContinue, BadValuesNameTheKey) {
  std::string m = error_of(two_grains + "[continue]\ngroove_width = \"-1 um\"\n");
  EXPECT_NE(m.find("continue.groove_width"), std::string::npos) << m;
  EXPECT_NE(m.find("greater than zero"), std::string::npos) << m;
  m = error_of(two_grains + "[continue]\ngroove_offset = \"half\"\n");
  EXPECT_NE(m.find("continue.groove_offset"), std::string::npos) << m;
  m = error_of(two_grains + "[continue]\ndrop_debris = 1\n");
  EXPECT_NE(m.find("continue.drop_debris"), std::string::npos) << m;
  m = error_of(two_grains + "[continue]\nrelax = 1\n");
  EXPECT_NE(m.find("relax"), std::string::npos) << m;
}

TEST(CaseContinue, GrooveOffsetMovesEveryGrainAlongY) {
  const setup::Case plain = read(two_grains);
  const setup::Case moved = read(two_grains + "[continue]\ngroove_offset = -0.5\ngroove_width = \"6 um\"\n");
  const setup::Workpiece w = setup::build_workpiece(plain);
  for (std::size_t k = 0; k < 2; ++k) {
    const setup::Grain a = setup::build_grain(plain, k, w);
    const setup::Grain b = setup::build_grain(moved, k, w);
    for (double t : {0.0, 5e-8, 2e-7}) {
      const scribesph::Vec3 pa = a.contact->path().position(t);
      const scribesph::Vec3 pb = b.contact->path().position(t);
      EXPECT_EQ(pb.x, pa.x) << "grain " << k;
      EXPECT_DOUBLE_EQ(pb.y - pa.y, -3e-6) << "grain " << k;
      EXPECT_EQ(pb.z, pa.z) << "grain " << k;
    }
    EXPECT_EQ(b.travel_to_block, a.travel_to_block);
  }
}

}  // namespace
