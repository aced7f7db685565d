// Porosity: the target fraction within one pore, reproducible by seed, locations honoured.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "geometry/porosity.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::geometry;
using setup::PoreLocation;
using setup::PorositySettings;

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
  setup::FiberSettings f;
  f.orientation = setup::FiberOrientation::transversal;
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

}  // namespace
