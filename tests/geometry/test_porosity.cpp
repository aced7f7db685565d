// Porosity: the target fraction within one pore, reproducible by seed, locations honoured.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "geometry/porosity.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::geometry;

const Lattice& block() {
  static const Lattice lattice = make_lattice({40e-6, 40e-6, 30e-6}, 1e-6);
  return lattice;
}

PorositySettings settings(double fraction, unsigned long long seed, PoreLocation where) {
  PorositySettings s;
  s.volume_fraction = fraction;
  s.pore_diameter = 3e-6;
  s.seed = seed;
  s.location = where;
  return s;
}

FiberLayout fibers() {
  FiberSettings f;
  f.orientation = FiberOrientation::transversal;
  return make_fiber_layout(f, block());
}

TEST(Porosity, ReachesTargetWithinOnePore) {
  const PorositySettings s = settings(0.05, 7, PoreLocation::anywhere);
  const PorosityResult r = make_pores(s, block(), nullptr);
  const double target = 0.05 * static_cast<double>(block().size());
  const double one_pore = 4.0 / 3.0 * std::numbers::pi * 1.5 * 1.5 * 1.5;  // particles at 1 um
  EXPECT_GE(static_cast<double>(r.removed), target);
  EXPECT_LE(static_cast<double>(r.removed), target + one_pore);
  std::size_t removed = 0;
  for (auto k : r.keep) removed += k == 0;
  EXPECT_EQ(removed, r.removed);
  EXPECT_NEAR(r.removed_fraction, 0.05, one_pore / static_cast<double>(block().size()));
  EXPECT_GT(r.pores, 10u);
}

TEST(Porosity, ReproducibleBySeed) {
  const auto a = make_pores(settings(0.03, 11, PoreLocation::anywhere), block(), nullptr);
  const auto b = make_pores(settings(0.03, 11, PoreLocation::anywhere), block(), nullptr);
  const auto c = make_pores(settings(0.03, 12, PoreLocation::anywhere), block(), nullptr);
  EXPECT_EQ(a.keep, b.keep);
  EXPECT_NE(a.keep, c.keep);
}

TEST(Porosity, MatrixPoresStayOutOfFibres) {
  const FiberLayout layout = fibers();
  const auto r = make_pores(settings(0.02, 3, PoreLocation::matrix), block(), &layout);
  for (std::size_t k = 0; k < block().nz; ++k)
    for (std::size_t j = 0; j < block().ny; ++j)
      for (std::size_t i = 0; i < block().nx; ++i)
        if (!r.keep[block().index(i, j, k)]) {
          ASSERT_FALSE(layout.contains(block().position(i, j, k)));
        }
  EXPECT_GE(r.removed_fraction, 0.02);
}

TEST(Porosity, InterfacePoresCutFibresAndMatrix) {
  const FiberLayout layout = fibers();
  const auto r = make_pores(settings(0.02, 3, PoreLocation::interface), block(), &layout);
  std::size_t fibre = 0, matrix = 0;
  for (std::size_t k = 0; k < block().nz; ++k)
    for (std::size_t j = 0; j < block().ny; ++j)
      for (std::size_t i = 0; i < block().nx; ++i)
        if (!r.keep[block().index(i, j, k)]) {
          const Vec3 p = block().position(i, j, k);
          EXPECT_LE(std::abs(layout.distance_to_nearest_axis(p) - layout.radius), 3e-6 + 1e-12);
          (layout.contains(p) ? fibre : matrix)++;
        }
  EXPECT_GT(fibre, 0u);
  EXPECT_GT(matrix, 0u);
}

TEST(Porosity, BadSettingsAreInputErrors) {
  EXPECT_THROW(make_pores(settings(-0.1, 1, PoreLocation::anywhere), block(), nullptr), InputError);
  EXPECT_THROW(make_pores(settings(0.95, 1, PoreLocation::anywhere), block(), nullptr), InputError);
  EXPECT_THROW(make_pores(settings(0.05, 1, PoreLocation::interface), block(), nullptr), InputError);
  PorositySettings tiny = settings(0.05, 1, PoreLocation::anywhere);
  tiny.pore_diameter = 0.5e-6;
  EXPECT_THROW(make_pores(tiny, block(), nullptr), InputError);
  // Pores of 12 um cannot fit in the 2 um matrix gaps and corner pockets of the paper's fibres.
  const FiberLayout layout = fibers();
  PorositySettings big = settings(0.01, 1, PoreLocation::matrix);
  big.pore_diameter = 12e-6;
  try {
    make_pores(big, block(), &layout);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("workpiece.porosity"), std::string::npos);
  }
  EXPECT_EQ(make_pores(settings(0.0, 1, PoreLocation::anywhere), block(), nullptr).removed, 0u);
}

// census_pores must count exactly what make_pores removes (overlapping pores included: 20 % of
// the block in 3 um pores overlap a lot), split between fibres and matrix and among the face groups.
TEST(Porosity, CensusCountsWhatMakePoresRemoves) {
  const FiberLayout layout = fibers();
  for (const PoreLocation where : {PoreLocation::anywhere, PoreLocation::matrix, PoreLocation::interface})
    for (const double fraction : {0.02, 0.2}) {
      if (where == PoreLocation::matrix && fraction > 0.1) continue;  // the matrix gaps cannot hold 20 %
      const PorositySettings s = settings(fraction, 11, where);
      const PorosityResult built = make_pores(s, block(), &layout);
      const PoreCensus census = census_pores(s, block(), &layout);
      std::size_t in_fibers = 0;
      FaceBitCounts by_faces{};
      const std::vector<Vec3> points = positions(block());
      const std::vector<std::uint8_t> faces = face_groups(block());
      for (std::size_t n = 0; n < points.size(); ++n) {
        if (built.keep[n]) continue;
        in_fibers += layout.contains(points[n]) ? 1 : 0;
        ++by_faces[faces[n]];
      }
      EXPECT_TRUE(census.exact);
      EXPECT_EQ(census.removed, built.removed) << fraction;
      EXPECT_EQ(census.pores, built.pores);
      EXPECT_EQ(census.removed_in_fibers, in_fibers);
      EXPECT_EQ(census.removed_by_faces, by_faces);
    }
}

// Past max_pores the census extrapolates: the target, split in the proportions of the pores placed.
TEST(Porosity, CensusExtrapolatesPastMaxPores) {
  const FiberLayout layout = fibers();
  const PorositySettings s = settings(0.05, 3, PoreLocation::anywhere);
  const PorosityResult built = make_pores(s, block(), &layout);
  const PoreCensus census = census_pores(s, block(), &layout, built.pores / 4);
  EXPECT_FALSE(census.exact);
  const auto target = static_cast<std::size_t>(std::ceil(0.05 * static_cast<double>(block().size())));
  EXPECT_EQ(census.removed, target);
  // Pores anywhere fall in the fibres about in the fibre ratio (61 %), to a sampling error of a
  // quarter of the pores' particles.
  const double share = static_cast<double>(census.removed_in_fibers) / static_cast<double>(census.removed);
  EXPECT_NEAR(share, fiber_ratio(layout, block()), 0.1);
}

}  // namespace
