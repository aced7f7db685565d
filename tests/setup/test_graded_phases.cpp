// Fibres and pores on a graded block's levels (setup/grading.hpp, docs/grading.md, "Materials on the
// levels"): the fine level is the uniform block's, fibre for fibre and pore for pore; a level that
// resolves the fibres keeps the fine lattice's fibre ratio within 2 %; the levels that do not carry
// the homogenised material of the fine lattice's fractions, and the block keeps its mass.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <tuple>

#include "geometry/fibers.hpp"
#include "material/homogenise.hpp"
#include "setup/grading.hpp"
#include "setup/grain_case.hpp"

namespace {
using namespace scribesph;
namespace test = scribesph::testing;

// 48 x 48 x 24 um at 1 um, fibres of 8 um at 12 um pitch along y (4 um of matrix between them),
// three levels (1, 2, 4 um) around a fine box of 16 x 16 x 8 um: the 2 um level resolves the fibres
// (8 / 2 = 4 cubes across, 2 cubes across the gap), the 4 um level does not (2 across).
std::string phases_case(const std::string& extra = "") {
  return R"([run]
end_time = "1 us"
[workpiece]
size = ["48 um", "48 um", "24 um"]
spacing = "1 um"
material = "matrix"
[workpiece.fibers]
material = "fiber"
diameter = "8 um"
pitch = "12 um"
orientation = "transversal"
[workpiece.grading]
levels = 3
layers = 2
fine_min = ["16 um", "-8 um", "-8 um"]
fine_max = ["32 um", "8 um", "0 um"]
)" + extra + R"(
[materials.matrix]
model = "jh2"
preset = "sic_matrix"
[materials.fiber]
model = "jh2"
preset = "sic_fiber"
)";
}

using Key = std::tuple<long, long, long>;  // a position in tenths of a micrometre
Key key_of(const Vec3& x) { return {std::lround(x.x * 1e7), std::lround(x.y * 1e7), std::lround(x.z * 1e7)}; }

std::size_t index_of(const setup::Workpiece& w, const std::string& name) {
  return setup::material_index(w.material_names, name, "test", "test.toml");
}

// The graded block's homogenised material has `expected`'s constants (to the last bits but the
// sums' order), and the block the uniform block's mass within a per cent (the coarse levels'
// sampling of the fibres and the mixture's density).
void expect_homogenised(const setup::Workpiece& w, const setup::Workpiece& u, const material::ElasticModuli& expected) {
  ASSERT_TRUE(w.homogenised_material);
  const material::ElasticModuli got = material::moduli_of(*w.materials[*w.homogenised_material]);
  EXPECT_DOUBLE_EQ(got.bulk, expected.bulk);
  EXPECT_DOUBLE_EQ(got.shear, expected.shear);
  EXPECT_DOUBLE_EQ(got.density, expected.density);
  double mw = 0.0, mu = 0.0;
  for (double m : w.particles.mass) mw += m;
  for (double m : u.particles.mass) mu += m;
  EXPECT_NEAR(mw / mu, 1.0, 0.01);
}

int level_of(const setup::Workpiece& w, std::size_t i) {
  return setup::level_of(w.particles.smoothing_length[i], 1.3e-6);  // h0 = 1.3 um
}

TEST(GradedPhases, FineLevelIsTheUniformBlocksAndCoarseLevelsAreHomogenised) {
  setup::Case c = test::read_test_case(phases_case());
  const setup::Workpiece w = setup::build_workpiece(c);
  c.workpiece.grading.reset();
  const setup::Workpiece u = setup::build_workpiece(c);
  std::map<Key, std::uint16_t> uniform;
  for (std::size_t i = 0; i < u.particles.size(); ++i) uniform[key_of(u.particles.position[i])] = u.particles.material[i];

  ASSERT_EQ(w.resolved_levels, 2);
  ASSERT_TRUE(w.homogenised_material);
  EXPECT_EQ(w.material_names.back(), "matrix+fiber");
  const std::size_t fiber = index_of(w, "fiber"), matrix = index_of(w, "matrix");
  std::size_t per_level[3] = {}, fibre_cubes_level1 = 0, fine = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const int l = level_of(w, i);
    ASSERT_GE(l, 0);
    ASSERT_LE(l, 2);
    ++per_level[l];
    const std::uint16_t m = w.particles.material[i];
    if (l == 0) {
      const auto it = uniform.find(key_of(w.particles.position[i]));
      ASSERT_NE(it, uniform.end());
      EXPECT_EQ(m, it->second) << "fine particle " << i;
      ++fine;
    } else if (l == 1) {
      EXPECT_TRUE(m == fiber || m == matrix);
      fibre_cubes_level1 += (m == fiber);
    } else {
      EXPECT_EQ(m, *w.homogenised_material);
    }
  }
  EXPECT_GT(fine, 0u);
  EXPECT_GT(fibre_cubes_level1, 0u);
  EXPECT_GT(per_level[2], 0u);
  EXPECT_EQ(w.particles_per_material[*w.homogenised_material], per_level[2]);

  // The 2 um level's fibre ratio against the fine lattice's over the same cubes.
  const geometry::FiberLayout layout = geometry::make_fiber_layout(*c.workpiece.fibers, w.lattice);
  setup::Case graded = test::read_test_case(phases_case());
  const geometry::GradedLattice g =
      setup::graded_lattice(graded, setup::fine_box(graded, nullptr, nullptr, 1e-6));
  const setup::LevelFiberRatio r = setup::fiber_cubes(layout, g, 2).ratios[1];
  EXPECT_EQ(r.cubes, per_level[1]);
  EXPECT_NEAR(r.by_cubes, r.by_fine_cells, 0.02 * r.by_fine_cells);
  EXPECT_EQ(static_cast<double>(fibre_cubes_level1) / static_cast<double>(per_level[1]), r.by_cubes);
  // Half a cube: the verdicts' fibre volume is the fine cells' to within 4 fine cells.
  EXPECT_LE(std::abs(r.by_cubes - r.by_fine_cells) * static_cast<double>(8 * r.cubes), 4.0);
  // Sampling the cubes' centres instead misses the fibre volume by far more.
  std::size_t by_centres = 0;
  for (const geometry::GradedCell& cell : g.cells)
    if (cell.level == 1) by_centres += layout.contains(g.centre(cell));
  EXPECT_GT(std::abs(static_cast<double>(by_centres) / static_cast<double>(r.cubes) / r.by_fine_cells - 1.0), 0.05);
  EXPECT_GT(r.by_fine_cells, 0.1);

  // The homogenised material: the Hill mean at the fine lattice's fibre ratio.
  expect_homogenised(w, u, material::hill_moduli(material::moduli_of(*u.materials[fiber]),
                                                 material::moduli_of(*u.materials[matrix]), *u.fiber_ratio));
}

TEST(GradedPhases, PoresAreTheUniformBlocksOnTheResolvingLevels) {
  // Pores of 6 um: the 2 um level resolves them (3 cubes across), the 4 um level does not.
  setup::Case c = test::read_test_case(
      phases_case("[workpiece.porosity]\nvolume_fraction = 0.05\npore_diameter = \"6 um\"\nseed = 7\n"));
  const setup::Workpiece w = setup::build_workpiece(c);
  c.workpiece.grading.reset();
  const setup::Workpiece u = setup::build_workpiece(c);
  ASSERT_EQ(w.resolved_levels, 2);
  ASSERT_TRUE(w.homogenised_material);
  EXPECT_EQ(w.material_names.back(), "matrix+fiber+pores");
  EXPECT_GT(w.pores_removed, 0u);

  // The fine box has the uniform block's particles exactly: the same pores cut it.
  const Vec3 lo{16e-6, -8e-6, -8e-6}, hi{32e-6, 8e-6, 0.0};
  const auto in_box = [&](const Vec3& x) {
    return x.x > lo.x && x.x < hi.x && x.y > lo.y && x.y < hi.y && x.z > lo.z && x.z < hi.z;
  };
  std::map<Key, std::uint16_t> fine_w, fine_u;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (in_box(w.particles.position[i])) fine_w[key_of(w.particles.position[i])] = w.particles.material[i];
  for (std::size_t i = 0; i < u.particles.size(); ++i)
    if (in_box(u.particles.position[i])) fine_u[key_of(u.particles.position[i])] = u.particles.material[i];
  EXPECT_EQ(fine_w, fine_u);
  EXPECT_LT(fine_u.size(), 16u * 16u * 8u);  // some pores cut the box (seed 7)

  // The homogenised material: the Hill mean of the solid's fibre fraction, then the pores' fraction.
  const double all = static_cast<double>(u.lattice.size()), removed = static_cast<double>(u.pores_removed);
  const std::size_t fiber = index_of(u, "fiber"), matrix = index_of(u, "matrix");
  const double fibers_left = static_cast<double>(u.particles_per_material[fiber]);
  const material::ElasticModuli solid = material::hill_moduli(
      material::moduli_of(*u.materials[fiber]), material::moduli_of(*u.materials[matrix]), fibers_left / (all - removed));
  expect_homogenised(w, u, material::with_spherical_pores(solid, removed / all));
}

TEST(GradedPhases, AFineLatticeLevelTooCoarseForTheFibresIsHomogenised) {
  // Fibres of 8 um at 9 um pitch leave 1 um of matrix: no coarser level resolves them.
  std::string text = phases_case();
  text.replace(text.find("pitch = \"12 um\""), 15, "pitch = \"9 um\" ");
  const setup::Workpiece w = setup::build_workpiece(test::read_test_case(text));
  EXPECT_EQ(w.resolved_levels, 1);
  ASSERT_TRUE(w.homogenised_material);
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (level_of(w, i) > 0) {
      EXPECT_EQ(w.particles.material[i], *w.homogenised_material);
    }
}

}  // namespace
