// The recursive coordinate bisection of parallel/bisection.hpp and the halo of
// parallel/decomposition.hpp (docs/mpi.md), against brute force: the cells cover all of space
// without overlap, their particle counts are balanced, parts_near finds exactly the cells within a
// radius, and a process's halo holds exactly the active particles of other cells within the list
// radius of its cell, so that every owned particle's neighbours are all at hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "parallel/bisection.hpp"
#include "parallel/decomposition.hpp"

namespace {
using namespace scribesph;
using parallel::Partition;

std::vector<Vec3> lattice(int nx, int ny, int nz, double spacing) {
  std::vector<Vec3> x;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) x.push_back(Vec3{i * spacing, j * spacing - 7.0 * spacing, -k * spacing});
  return x;
}

std::vector<Vec3> cloud(std::size_t n, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Vec3> x(n);
  for (Vec3& p : x) p = {u(rng), 0.5 * u(rng), 0.25 * u(rng)};
  return x;
}

std::vector<std::size_t> counts(const Partition& p, const std::vector<Vec3>& x) {
  std::vector<std::size_t> c(static_cast<std::size_t>(p.parts()), 0);
  for (const Vec3& v : x) ++c[static_cast<std::size_t>(p.owner(v))];
  return c;
}

// Independently of distance2: the point of the box nearest to x, then the squared distance to it.
double distance2_by_clamp(const parallel::Box& b, const Vec3& x) {
  const Vec3 q{std::clamp(x.x, b.lo.x, b.hi.x), std::clamp(x.y, b.lo.y, b.hi.y), std::clamp(x.z, b.lo.z, b.hi.z)};
  return norm2(x - q);
}

TEST(Bisection, EveryPointOfSpaceLiesInExactlyOneCellTheOwners) {
  const std::vector<Vec3> x = lattice(20, 15, 10, 1e-6);
  std::vector<Vec3> probes = cloud(2000, 1e-4, 7);  // far beyond the block too
  probes.insert(probes.end(), x.begin(), x.end());
  for (int parts = 1; parts <= 7; ++parts) {
    const Partition p = Partition::bisect(x, parts);
    ASSERT_EQ(p.parts(), parts);
    for (const Vec3& v : probes) {
      int containing = 0;
      for (int r = 0; r < parts; ++r) containing += p.cell(r).contains(v) ? 1 : 0;
      ASSERT_EQ(containing, 1) << parts << " parts";
      ASSERT_TRUE(p.cell(p.owner(v)).contains(v)) << parts << " parts";
    }
  }
}

TEST(Bisection, CountsAreBalancedToTheLatticePlanes) {
  // Powers of two on a cube of 16^3: every cut falls between planes at exactly half.
  const std::vector<Vec3> cube = lattice(16, 16, 16, 1e-6);
  for (const int parts : {1, 2, 4, 8}) {
    for (const std::size_t c : counts(Partition::bisect(cube, parts), cube)) EXPECT_EQ(c, cube.size() / parts);
  }
  // Other counts: within one plane of the block (20 x 15 particles at most) of the ideal share.
  const std::vector<Vec3> block = lattice(20, 15, 10, 1e-6);
  for (int parts = 1; parts <= 7; ++parts) {
    const std::vector<std::size_t> c = counts(Partition::bisect(block, parts), block);
    const double ideal = static_cast<double>(block.size()) / parts;
    for (const std::size_t k : c) EXPECT_LE(std::abs(static_cast<double>(k) - ideal), 300.0) << parts << " parts";
  }
  // Without ties every cut is at its target: the shares differ from the ideal by rounding only.
  const std::vector<Vec3> random = cloud(1001, 1e-5, 3);
  for (int parts = 1; parts <= 8; ++parts) {
    const double ideal = static_cast<double>(random.size()) / parts;
    for (const std::size_t k : counts(Partition::bisect(random, parts), random))
      EXPECT_LE(std::abs(static_cast<double>(k) - ideal), 2.0) << parts << " parts";
  }
}

TEST(Bisection, MoreCellsThanDistinctPositionsLeavesSomeEmptyButCoversSpace) {
  const std::vector<Vec3> two{{0.0, 0.0, 0.0}, {1e-6, 0.0, 0.0}};
  const Partition p = Partition::bisect(two, 5);
  std::vector<std::size_t> c = counts(p, two);
  EXPECT_EQ(std::count(c.begin(), c.end(), 1u), 2);
  for (const Vec3& v : cloud(500, 1e-3, 11)) EXPECT_TRUE(p.cell(p.owner(v)).contains(v));
}

TEST(Bisection, PartsNearAreExactlyTheCellsWithinTheRadius) {
  const std::vector<Vec3> x = lattice(20, 15, 10, 1e-6);
  const Partition p = Partition::bisect(x, 6);
  std::vector<int> near;
  for (const Vec3& v : cloud(3000, 2e-5, 5)) {
    const double radius = 2.8e-6;
    const int owner = p.owner(v);
    p.parts_near(v, radius, owner, near);
    std::vector<int> expected;
    for (int r = 0; r < p.parts(); ++r)
      if (r != owner && distance2_by_clamp(p.cell(r), v) < radius * radius) expected.push_back(r);
    ASSERT_EQ(near, expected);
  }
}

TEST(Halo, HoldsExactlyTheActiveParticlesOfOtherCellsWithinTheListRadius) {
  std::vector<Vec3> x = lattice(20, 15, 10, 1e-6);
  // Jitter: positions off the lattice, as after some steps.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> jitter(-0.3e-6, 0.3e-6);
  for (Vec3& v : x) v += Vec3{jitter(rng), jitter(rng), jitter(rng)};
  std::vector<std::uint8_t> active(x.size(), 1);
  for (std::size_t i = 0; i < x.size(); i += 7) active[i] = 0;  // eroded: no copies
  const double radius = 2.808e-6;  // 1.3 spacing x 2 x 1.08, the solver's list radius
  const Partition p = Partition::bisect(x, 5);
  for (int part = 0; part < p.parts(); ++part) {
    const parallel::Arrangement a = parallel::arrange(p, part, x, active, radius);
    std::vector<std::uint32_t> owned, halo;
    for (std::uint32_t i = 0; i < x.size(); ++i) {
      if (p.owner(x[i]) == part) owned.push_back(i);
      else if (active[i] && distance2_by_clamp(p.cell(part), x[i]) < radius * radius) halo.push_back(i);
    }
    EXPECT_EQ(a.owned, owned);
    EXPECT_EQ(a.halo, halo);
    // What the halo is for: every active neighbour of an owned particle is owned or a copy.
    std::vector<std::uint8_t> held(x.size(), 0);
    for (const std::uint32_t i : a.owned) held[i] = 1;
    for (const std::uint32_t i : a.halo) held[i] = 1;
    for (const std::uint32_t i : a.owned) {
      for (std::uint32_t j = 0; j < x.size(); ++j) {
        if (active[j] && norm2(x[j] - x[i]) < radius * radius) {
          ASSERT_TRUE(held[j]) << i << " " << j;
        }
      }
    }
  }
}

// A graded block's halo (docs/mpi.md, "Halos of the local radius"): fine particles (list radius R)
// where x < 8 um, coarse ones (twice the spacing, 2R) beyond. Each part's halo holds every active
// particle that some owned particle pairs with, |x_i − x_k| < (R_i + R_k)/2, and is no larger than
// the halo of the coarsest radius, and much smaller where the parts are fine.
TEST(Halo, OfALocalRadiusHoldsEveryPairOfAGradedBlockAndLessThanTheCoarsest) {
  const double s = 1e-6, fine_r = 2.808e-6;
  std::vector<Vec3> x;
  std::vector<double> radii;
  for (const Vec3& v : lattice(8, 14, 8, s)) {
    x.push_back(v);
    radii.push_back(fine_r);
  }
  for (const Vec3& v : lattice(6, 7, 4, 2 * s)) {
    x.push_back(v + Vec3{8.5 * s, 0.5 * s, -0.5 * s});
    radii.push_back(2 * fine_r);
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.2e-6, 0.2e-6);
  for (Vec3& v : x) v += Vec3{jitter(rng), jitter(rng), jitter(rng)};
  std::vector<std::uint8_t> active(x.size(), 1);
  for (std::size_t i = 3; i < x.size(); i += 11) active[i] = 0;
  const Partition p = Partition::bisect(x, 6);
  const std::vector<double> reach = parallel::part_reach(p, x, active, radii);
  std::size_t local_total = 0, coarsest_total = 0;
  for (int part = 0; part < p.parts(); ++part) {
    double expected_reach = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (active[i] && p.owner(x[i]) == part) expected_reach = std::max(expected_reach, radii[i]);
    EXPECT_EQ(reach[static_cast<std::size_t>(part)], expected_reach);
    const parallel::Arrangement a = parallel::arrange(p, part, x, active, radii, reach);
    const parallel::Arrangement widest = parallel::arrange(p, part, x, active, 2 * fine_r);
    EXPECT_EQ(a.owned, widest.owned);
    EXPECT_TRUE(std::includes(widest.halo.begin(), widest.halo.end(), a.halo.begin(), a.halo.end()));
    local_total += a.halo.size();
    coarsest_total += widest.halo.size();
    std::vector<std::uint8_t> held(x.size(), 0);
    for (const std::uint32_t i : a.owned) held[i] = 1;
    for (const std::uint32_t i : a.halo) held[i] = 1;
    for (const std::uint32_t i : a.owned) {
      if (!active[i]) continue;
      for (std::uint32_t k = 0; k < x.size(); ++k) {
        const double pair = 0.5 * (radii[i] + radii[k]);
        if (active[k] && norm2(x[k] - x[i]) < pair * pair) {
          ASSERT_TRUE(held[k]) << part << ": " << i << " " << k;
        }
      }
    }
  }
  EXPECT_LT(static_cast<double>(local_total), 0.8 * static_cast<double>(coarsest_total));
}

}  // namespace

namespace {
// Re-balancing by measured cost: with weights the cut shares out the weight, to the nearest plane.
TEST(Bisection, WeightsMoveTheCutToShareTheWeight) {
  std::vector<Vec3> x;
  std::vector<double> w;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 20; ++i) {
        x.push_back(Vec3{i + 0.5, j + 0.5, k + 0.5});
        w.push_back(i >= 10 ? 3.0 : 1.0);  // the right half three times as costly
      }
  // 100 particles a plane: prefix weights 1000 after ten planes, then 1300, 1600, 1900, 2200; half
  // of 4000 is nearest to 1900: thirteen planes on the low side.
  const Partition weighted = Partition::bisect(x, 2, w);
  EXPECT_EQ(counts(weighted, x)[0], 1300u);
  // Without weights, by count: ten planes.
  EXPECT_EQ(counts(Partition::bisect(x, 2), x)[0], 2000u / 2);
  // Equal weights cut as the count does.
  const std::vector<double> ones(x.size(), 1.0);
  const Partition even = Partition::bisect(x, 4, ones), plain = Partition::bisect(x, 4);
  EXPECT_EQ(counts(even, x), counts(plain, x));
}
}  // namespace
