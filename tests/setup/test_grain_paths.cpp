// The paths other than the +x scribe, through the case reader and setup::build_grain: an
// indentation placed over the middle of the top face (its turn, hold and unload), a straight scribe
// along +y from a given start, the wheel's arc placed with its lowest point under the block's
// middle and the grain start_gap in front of it (closed forms for a sphere), and the bad inputs of
// each, refused with the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "io/case_reader.hpp"
#include "setup/build.hpp"
#include "setup/grain.hpp"
#include "setup/grain_case.hpp"

namespace {
using namespace scribesph;
namespace t = scribesph::testing;

constexpr double um = 1e-6;

// The block of tests/setup/grain_case.hpp with a sphere of radius 5 um; `grain_keys` is the rest
// of [tool].
using Built = t::BuiltGrain;

Built build(const std::string& grain_keys) {
  return t::build_grain_case(t::grain_block_case("shape = \"sphere\"\nradius = \"5 um\"\n" + grain_keys));
}

void expect_error(const std::string& grain_keys, const std::string& key, const std::string& what) {
  try {
    build(grain_keys);
    ADD_FAILURE() << "no InputError for " << key;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("test.toml", 0), 0u) << m;
    EXPECT_NE(m.find(key + ": "), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(GrainPaths, IndentationStartsStartGapAboveTheMiddleAndTurnsAtTheDepth) {
  const Built b = build(
      "direction = [0, 0, -1]\ndepth_of_cut = \"3 um\"\nstart_gap = \"1 um\"\nspeed = \"2 m/s\"\nhold = \"1 ns\"\n"
      "unload = true\n");
  const contact::GrainContact& g = *b.grain.contact;
  EXPECT_NEAR(norm(g.position(0.0) - Vec3{20 * um, 0.0, 1 * um}), 0.0, 1e-18);
  // 4 um down at 2 m/s: the turn at 2 ns, 3 um below the surface; held 1 ns; back up after.
  const double turn = 4 * um / 2.0;
  EXPECT_NEAR(g.position(turn).z, -3 * um, 1e-18);
  EXPECT_NEAR(g.position(turn + 0.5e-9).z, -3 * um, 1e-18);
  EXPECT_NEAR(g.position(turn + 2e-9).z, -3 * um + 2.0 * 1e-9, 1e-18);
  EXPECT_TRUE(g.path().unloading(turn + 1.5e-9));
  EXPECT_NEAR(g.path().penetration(turn), 3 * um, 1e-18);
  // First contact after start_gap; "through the block" is the loading from there to the turn.
  EXPECT_NEAR(b.grain.travel_to_block, 1 * um, 1e-18);
  EXPECT_NEAR(b.grain.travel_through_block, 3 * um, 1e-18);
  EXPECT_EQ(b.c.grains.front().unload, true);
  EXPECT_DOUBLE_EQ(b.c.grains.front().hold, 1e-9);
}

TEST(GrainPaths, ObliqueIndentationFromAGivenStart) {
  const Built b = build("direction = [1, 0, -1]\ndepth_of_cut = \"2 um\"\nstart = [\"10 um\", \"3 um\", \"2 um\"]\n");
  const contact::GrainContact& g = *b.grain.contact;
  const double speed = b.c.grains.front().speed;
  // 4 um down at 45 degrees: sqrt(32) um of path; penetration along the path sqrt(8) um at the turn.
  const double turn = std::sqrt(32.0) * um / speed;
  EXPECT_NEAR(norm(g.position(turn) - Vec3{14 * um, 3 * um, -2 * um}), 0.0, 1e-17);
  EXPECT_NEAR(g.path().penetration(turn), std::sqrt(8.0) * um, 1e-17);
  EXPECT_NEAR(b.grain.travel_to_block, std::sqrt(8.0) * um, 1e-17);
}

TEST(GrainPaths, StraightScribeAlongYFromAGivenStart) {
  // Along +y from y = -25 um, 2 um deep: the cap below z = 0 has radius sqrt(25 - 9) = 4 um, so its
  // front reaches the block's side y = -15 um after 6 um; the reference point leaves at y = 15 um.
  const Built b = build("direction = [0, 1, 0]\nstart = [\"20 um\", \"-25 um\", \"-2 um\"]\n");
  EXPECT_NEAR(b.grain.travel_to_block, 6 * um, 1e-12 * um);
  EXPECT_NEAR(b.grain.travel_through_block, 40 * um - 6 * um, 1e-12 * um);
}

TEST(GrainPaths, ArcLowestPointUnderTheMiddleAndTheGrainStartGapInFront) {
  const Built b = build("path = \"arc\"\nwheel_radius = \"100 um\"\ndepth_of_cut = \"3 um\"\nstart_gap = \"1 um\"\n");
  const contact::GrainContact& g = *b.grain.contact;
  const auto& arc = std::get<contact::ArcPath>(g.path().kind());
  // Lowest point (20, 0, -3) um at t_low; feed 0: the circle of radius 100 um above it.
  EXPECT_NEAR(norm(arc.lowest - Vec3{20 * um, 0.0, -3 * um}), 0.0, 1e-18);
  const double R = 100 * um, omega = b.c.grains.front().speed / R;
  auto circle = [&](double t) {
    const double phi = omega * (t - arc.time_of_lowest);
    return Vec3{20 * um + R * std::sin(phi), 0.0, -3 * um + R * (1 - std::cos(phi))};
  };
  EXPECT_LT(norm(g.position(0.0) - circle(0.0)), 1e-15);
  // At t = 0 the sphere's cap below z = 0, of radius sqrt(2 r h - h^2) at the reference point's depth
  // h, reaches x = -start_gap.
  const Vec3 r0 = g.position(0.0);
  const double h = -r0.z, cap = std::sqrt(2 * 5 * um * h - h * h);
  EXPECT_NEAR(r0.x + cap, -1 * um, 1e-6 * um);
  // The cap widens as the grain goes down: its front reaches x = 0 before start_gap of travel.
  EXPECT_LT(b.grain.travel_to_block, 1 * um);
  EXPECT_GT(b.grain.travel_to_block, 0.5 * um);
}

TEST(GrainPathsBadInput, HoldOrUnloadWithoutIndentation) {
  expect_error("depth_of_cut = \"2 um\"\nhold = \"1 ns\"\n", "tool.hold", "only to an indentation");
  expect_error("depth_of_cut = \"2 um\"\nunload = true\n", "tool.unload", "only to an indentation");
  expect_error("direction = [0, 0, -1]\nunload = \"yes\"\n", "tool.unload", "true or false");
}

TEST(GrainPathsBadInput, IndentationThatMissesOrStartsTooLow) {
  expect_error("direction = [0, 0, -1]\nstart = [\"50 um\", 0, \"2 um\"]\ndepth_of_cut = \"2 um\"\n", "tool.start",
               "never reaches the block");
  expect_error("direction = [1, 0, -0.1]\ndepth_of_cut = \"2 um\"\nstart = [\"36 um\", 0, \"0.2 um\"]\n", "tool.start",
               "beside the block");
  expect_error("direction = [0, 0, -1]\ndepth_of_cut = \"2 um\"\nstart = [\"20 um\", 0, \"-3 um\"]\n", "tool.start",
               "inside the block");
  expect_error("direction = [0, 0, -1]\ndepth_of_cut = \"2 um\"\ninclination = \"1 deg\"\n", "tool.inclination",
               "not tilted");
}

TEST(GrainPathsBadInput, ArcKeys) {
  expect_error("path = \"arc\"\ndepth_of_cut = \"3 um\"\n", "tool.wheel_radius", "missing");
  expect_error("path = \"arc\"\nwheel_radius = \"2 um\"\ndepth_of_cut = \"3 um\"\n", "tool.wheel_radius",
               "below the depth of cut");
  expect_error("path = \"arc\"\nwheel_radius = \"1 m\"\ndepth_of_cut = 0\n", "tool.depth_of_cut", "lowest point");
  expect_error("path = \"arc\"\nwheel_radius = \"1 m\"\nstart = [0, 0, \"1 um\"]\n", "tool.start", "not used");
  expect_error("path = \"arc\"\nwheel_radius = \"1 m\"\nfeed = \"30 m/s\"\n", "tool.feed", "not below");
  expect_error("wheel_radius = \"1 m\"\n", "tool.wheel_radius", "only to path = \"arc\"");
  expect_error("path = \"wheel\"\n", "tool.path", "unknown grain path");
}

}  // namespace
