// The grain against the block's supports (setup/fixed_faces): a case whose grain ploughs out through
// a fixed face, or touches a fixed particle, is refused before the run, at the travel the geometry
// gives; a grain that passes along a fixed face, or stops short of it, is not.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "setup/fixed_faces.hpp"
#include "setup/grain_case.hpp"

namespace {
using namespace scribesph;
namespace t = scribesph::testing;

constexpr double um = 1e-6;

// The block of tests/setup/grain_case.hpp with the faces `fixed` held and a sphere of radius 4 um
// at 20 m/s; `grain_keys` is the rest of [tool], `run` the body of [run].
std::string case_text(const std::string& fixed, const std::string& run, const std::string& grain_keys) {
  return t::grain_block_case("shape = \"sphere\"\nradius = \"4 um\"\nspeed = \"20 m/s\"\n" + grain_keys,
                                   run + "\n", "fixed = " + fixed + "\n");
}

using Model = t::BuiltGrain;

Model model(const std::string& text) { return t::build_grain_case(text); }

double end_time(const Model& m) { return setup::run_end_time(m.c, m.grain.contact.get()); }

std::optional<setup::FixedFaceReach> reach(const Model& m) {
  return setup::fixed_face_reach(*m.grain.contact, m.workpiece.lattice,
                                 geometry::face_mask_from_names(m.c.workpiece.fixed, "workpiece.fixed"), end_time(m));
}

std::string refusal(const Model& m) {
  try {
    setup::check_fixed_faces(m.c, m.workpiece.lattice, *m.grain.contact, end_time(m));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Scribing along +x 8 um deep: the centre runs at y = 0, z = -4 um, starting at x = -5 um (its
// equator start_gap = 1 um in front of x = 0). The nearest points of the back layer (x = 39 um) lie
// at y = +-1, z = -3 or -5 um, sqrt(2) um off the centre line, so the surface comes within one
// spacing (2 um) of them once (39 - x_c)^2 + 2 < 6^2: x_c > 39 - sqrt(34) um, after a travel of
// 44 - sqrt(34) = 38.17 um; the check samples every quarter spacing.
TEST(FixedFaces, ScribeThroughTheFixedBackFaceIsRefusedWhereItReachesTheSupport) {
  const std::string grain = "depth_of_cut = \"8 um\"\nstart_gap = \"1 um\"\n";
  const Model m = model(case_text(R"(["bottom", "back", "left", "right"])", "travel = \"60 um\"", grain));
  const std::optional<setup::FixedFaceReach> r = reach(m);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->face, geometry::face_back);
  EXPECT_NEAR(r->particle.x, 39 * um, 1e-12);
  const double exact = (44.0 - std::sqrt(34.0)) * um;
  EXPECT_GE(r->travel, exact);
  EXPECT_LE(r->travel, exact + 0.5 * um);
  EXPECT_DOUBLE_EQ(r->clearance, 2 * um);
  const std::string message = refusal(m);
  EXPECT_NE(message.find("test.toml: workpiece.fixed: "), std::string::npos) << message;
  EXPECT_NE(message.find("fixed back face"), std::string::npos) << message;
  EXPECT_NE(message.find("crush the last particle layer"), std::string::npos) << message;

  // Stopping short of it, or with the back face free, the same grain is accepted.
  EXPECT_FALSE(reach(model(case_text(R"(["bottom", "back", "left", "right"])", "travel = \"38 um\"", grain))));
  EXPECT_FALSE(reach(model(case_text(R"(["bottom", "left", "right"])", "travel = \"60 um\"", grain))));
  EXPECT_EQ(refusal(model(case_text(R"(["bottom", "left", "right"])", "travel = \"60 um\"", grain))), "");
}

// Passing along the fixed right face (y = 14 um) the grain may come close; touching a fixed
// particle (its centre inside the grain) it may not. Centre at y = y0, z = -4 um: the nearest
// right-face points are at z = -3 and -5 um, so the gap is sqrt((14 - y0)^2 + 1) - 4 um.
TEST(FixedFaces, PassingAlongAFixedFaceIsAllowedTouchingItIsNot) {
  auto at = [](double y0) {
    return model(case_text(R"(["bottom", "left", "right"])", "travel = \"30 um\"",
                           "start = [\"-6 um\", \"" + std::to_string(y0) + " um\", \"-8 um\"]\n"));
  };
  EXPECT_FALSE(reach(at(7.07))) << "a gap of 3 um, 1.5 spacings";
  EXPECT_FALSE(reach(at(10.0))) << "a gap of sqrt(17) - 4 = 0.12 um";
  const Model close = at(10.5);  // a gap of sqrt(13.25) - 4 = -0.36 um: inside
  const std::optional<setup::FixedFaceReach> r = reach(close);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->face, geometry::face_right);
  EXPECT_DOUBLE_EQ(r->clearance, 0.0);
  EXPECT_NE(refusal(close).find("touches the fixed right face"), std::string::npos) << refusal(close);
}

// An indentation moves out through the bottom: the sphere's lowest point at -depth, the nearest
// bottom points (z = -19 um) sqrt(2) um off its axis (x = 20, y = 0): the gap is
// sqrt(2 + (19 - (depth - 4))^2) - 4 um, 3.1 um at a 16 um depth (accepted), 1.2 um at 18 um.
TEST(FixedFaces, IndentationTowardsTheFixedBottom) {
  const std::string fixed = R"(["bottom"])";
  EXPECT_FALSE(reach(model(case_text(fixed, "end_time = \"1 us\"",
                                     "direction = [0, 0, -1]\ndepth_of_cut = \"16 um\"\n"))));
  const Model deep = model(case_text(fixed, "end_time = \"1 us\"", "direction = [0, 0, -1]\ndepth_of_cut = \"18 um\"\n"));
  const std::optional<setup::FixedFaceReach> r = reach(deep);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->face, geometry::face_bottom);
  EXPECT_DOUBLE_EQ(r->clearance, 2 * um);
}

}  // namespace
