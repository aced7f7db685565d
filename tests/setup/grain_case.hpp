#pragma once
// The grain tests' case (tests/setup): a 40 x 30 x 20 um elastic block at 2 um (lattice x = 1..39,
// y = -14..14, z = -1..-19 um; E = 200 GPa, nu = 0.25, 3000 kg/m^3) with a grain, read and built
// as a run builds it.
#include <string>

#include "io/case_reader.hpp"
#include "setup/build.hpp"
#include "setup/case.hpp"
#include "setup/grain.hpp"

namespace scribesph::testing {

// `run` is the body of [run], `workpiece_extra` more [workpiece] lines, `tool` the body of [tool].
inline std::string grain_block_case(const std::string& tool, const std::string& run = "end_time = \"1 us\"\n",
                                    const std::string& workpiece_extra = "") {
  return "[run]\n" + run + R"(
[workpiece]
size = ["40 um", "30 um", "20 um"]
spacing = "2 um"
material = "m"
)" + workpiece_extra +
         R"(
[materials.m]
model = "elastic"
density = "3000 kg/m^3"
youngs_modulus = "200 GPa"
poisson_ratio = 0.25
[tool]
)" + tool;
}

inline setup::Case read_test_case(const std::string& text) {
  toml::table table = io::parse_case_text(text, "test.toml");
  return io::read_case(table, "test.toml");
}

struct BuiltGrain {
  setup::Case c;
  setup::Workpiece workpiece;
  setup::Grain grain;
};

// The case of `text` ("test.toml"), its workpiece and its grain.
inline BuiltGrain build_grain_case(const std::string& text) {
  BuiltGrain b;
  b.c = read_test_case(text);
  b.workpiece = setup::build_workpiece(b.c);
  b.grain = setup::build_grain(b.c, b.workpiece);
  return b;
}

}  // namespace scribesph::testing
