// The graded block of a case (setup/grading.hpp, docs/grading.md): the fine box a grain's cut
// sweeps, against the closed form of a spherical grain's cap, grown by the margin and clipped to the
// block; the fine box fine in the layout; the errors naming the key; the block's masses and
// smoothing lengths. Fibres and pores on the levels: tests/setup/test_graded_phases.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "setup/grading.hpp"
#include "setup/grain_case.hpp"

namespace {
using namespace scribesph;
namespace test = scribesph::testing;

// A sphere of radius 4 um scribing 20 um along x at 2 um depth through the 40 x 30 x 20 um block at
// 2 um spacing.
const std::string sphere_scribe = test::grain_block_case(
    "shape = \"sphere\"\nradius = \"4 um\"\ndepth_of_cut = \"2 um\"\nspeed = \"20 m/s\"\ndirection = [1, 0, 0]\n",
    "travel = \"20 um\"\n");

TEST(Grading, SweptBoxOfASphereIsItsCapAlongThePath) {
  const test::BuiltGrain b = test::build_grain_case(sphere_scribe);
  const double end = setup::run_end_time(b.c, b.grain.contact.get());
  const std::optional<setup::SweptBox> swept =
      setup::swept_cut_box(b.grain.geometry, *b.grain.contact, end, b.c.workpiece.spacing);
  ASSERT_TRUE(swept);
  // The cap below z = 0: depth d = 2 um of a sphere of R = 4 um, radius a = sqrt(R^2 - (R - d)^2). Its
  // front starts start_gap = 2 um before the block (x = -2 um) and moves 20 um.
  const double a = std::sqrt(16.0 - 4.0) * 1e-6;
  const double tol = 1e-12;
  EXPECT_NEAR(swept->min.x, -2e-6 - 2.0 * a, tol);
  EXPECT_NEAR(swept->max.x, 18e-6, tol);
  EXPECT_NEAR(swept->min.y, -a, tol);
  EXPECT_NEAR(swept->max.y, a, tol);
  EXPECT_NEAR(swept->min.z, -2e-6, tol);
  EXPECT_EQ(swept->max.z, 0.0);

  // The default fine box: grown by 3 h = 3 * 1.3 * 2 um and clipped to the block [0, 40] x [-15, 15] x [-20, 0].
  setup::Case graded = b.c;
  graded.workpiece.grading = setup::GradingSettings{}; graded.workpiece.grading->levels = 2;
  const setup::FineBox box = setup::fine_box(graded, &b.grain.geometry, b.grain.contact.get(), end);
  EXPECT_TRUE(box.from_grain);
  const double m = 7.8e-6;
  EXPECT_NEAR(box.min.x, 0.0, tol);
  EXPECT_NEAR(box.max.x, 18e-6 + m, tol);
  EXPECT_NEAR(box.min.y, -a - m, tol);
  EXPECT_NEAR(box.max.y, a + m, tol);
  EXPECT_NEAR(box.min.z, -2e-6 - m, tol);
  EXPECT_NEAR(box.max.z, 0.0, tol);

  // A margin of its own.
  graded.workpiece.grading->margin = 3e-6;
  const setup::FineBox narrow = setup::fine_box(graded, &b.grain.geometry, b.grain.contact.get(), end);
  EXPECT_NEAR(narrow.max.y, a + 3e-6, tol);

  // Every lattice point in the fine box is on the fine level.
  const geometry::GradedLattice g = setup::graded_lattice(graded, box);
  ASSERT_EQ(g.cells_per_level.size(), 2u);
  EXPECT_GT(g.cells_per_level[1], 0u);
  std::size_t fine_in_box = 0, inside = 0;
  for (const geometry::GradedCell& c : g.cells) {
    const Vec3 x = g.centre(c);
    const bool in = x.x > box.min.x && x.x < box.max.x && x.y > box.min.y && x.y < box.max.y && x.z > box.min.z &&
                    x.z < box.max.z;
    if (!in) continue;
    ++inside;
    if (c.level == 0) ++fine_in_box;
  }
  EXPECT_GT(inside, 0u);
  EXPECT_EQ(fine_in_box, inside);
}

TEST(Grading, AGivenFineBoxIsUsedAsItIs) {
  setup::Case c = test::read_test_case(test::grain_block_case(
      "shape = \"sphere\"\nradius = \"4 um\"\ndepth_of_cut = \"2 um\"\n", "travel = \"20 um\"\n",
      "[workpiece.grading]\nlevels = 2\nfine_min = [\"0 um\", \"-4 um\", \"-6 um\"]\nfine_max = [\"20 um\", \"4 um\", "
      "\"0 um\"]\n"));
  const setup::FineBox box = setup::fine_box(c, nullptr, nullptr, 1e-6);
  EXPECT_FALSE(box.from_grain);
  EXPECT_DOUBLE_EQ(box.min.y, -4e-6);
  EXPECT_DOUBLE_EQ(box.max.x, 20e-6);
}

TEST(Grading, ErrorsNameTheKey) {
  setup::Case c = test::read_test_case(test::grain_block_case(
      "shape = \"sphere\"\nradius = \"4 um\"\ndepth_of_cut = \"2 um\"\n", "travel = \"20 um\"\n",
      "[workpiece.grading]\nlevels = 2\n"));
  try {
    setup::fine_box(c, nullptr, nullptr, 1e-6);
    FAIL() << "a fine box without a grain";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.toml: workpiece.grading.fine_min: missing; a case without [tool]"),
              std::string::npos)
        << e.what();
  }
  // levels = 1 builds the uniform block.
  c.workpiece.grading->levels = 1;
  EXPECT_EQ(setup::build_workpiece(c).particles.size(), 20u * 15u * 10u);
}

// The graded block's particles: one per cube, at its centre, with the cube's mass and h = 1.3 × its
// spacing; the masses add up to the block's, the fixed faces are the cubes on them.
TEST(Grading, TheBlockHasTheCubesMassesAndSmoothingLengths) {
  const setup::Case c = test::read_test_case(test::grain_block_case(
      "shape = \"sphere\"\nradius = \"4 um\"\ndepth_of_cut = \"2 um\"\n", "travel = \"20 um\"\n",
      "[workpiece.grading]\nlevels = 3\nlayers = 2\nfine_min = [\"0 um\", \"-4 um\", \"-4 um\"]\nfine_max = [\"8 um\", \"4 um\", \"0 um\"]\n"));
  const setup::Workpiece w = setup::build_workpiece(c);
  const sph::Particles& p = w.particles;
  const double rho = 3000.0, s0 = 2e-6, block = 40e-6 * 30e-6 * 20e-6;
  double mass = 0.0;
  std::size_t per_level[3] = {};
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass += p.mass[i];
    const double side = std::cbrt(p.mass[i] / rho) / s0;  // 1, 2 or 4 fine spacings
    const int level = static_cast<int>(std::lround(std::log2(side)));
    ASSERT_GE(level, 0);
    ASSERT_LE(level, 2);
    ++per_level[level];
    EXPECT_NEAR(p.smoothing_length[i], 1.3 * s0 * std::ldexp(1.0, level), 1e-18) << i;
    // A particle on the bottom face (fixed by default) sits half its cube above it.
    if (p.faces[i] & geometry::face_bottom) {
      EXPECT_NEAR(p.position[i].z, -20e-6 + 0.5 * s0 * std::ldexp(1.0, level), 1e-15);
      EXPECT_TRUE(p.is_fixed(i));
    }
  }
  EXPECT_NEAR(mass, rho * block, 1e-12 * rho * block);
  EXPECT_GT(per_level[0], 0u);
  EXPECT_GT(per_level[1], 0u);
  EXPECT_GT(per_level[2], 0u);
  EXPECT_LT(p.size(), 20u * 15u * 10u);
}

}  // namespace
