// Verlet neighbour lists against a brute-force search: the same neighbours, sorted by index, for
// lattices, random clouds, inactive particles and fragments flung far from the rest.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "sph/neighbour_list.hpp"
#include "sph/particles.hpp"

namespace {
using namespace scribesph;

// Every active j != i within `radius` of active i, in index order.
std::vector<std::vector<std::uint32_t>> brute_force(const std::vector<Vec3>& x, const std::vector<std::uint8_t>& active,
                                                    double radius) {
  std::vector<std::vector<std::uint32_t>> lists(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!active[i]) continue;
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (j != i && active[j] && norm2(x[j] - x[i]) < radius * radius) lists[i].push_back(static_cast<std::uint32_t>(j));
    }
  }
  return lists;
}

void expect_same_lists(const sph::NeighbourList& list, const std::vector<std::vector<std::uint32_t>>& expected) {
  std::size_t total = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto got = list.of(i);
    ASSERT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), expected[i]) << "particle " << i;
    total += expected[i].size();
  }
  EXPECT_EQ(list.total_pairs(), total);
}

TEST(NeighbourList, LatticeMatchesBruteForce) {
  const double dp = 1e-6, radius = 2.0 * 1.3 * dp * 1.1;
  std::vector<Vec3> x;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 9; ++i) x.push_back({(i + 0.5) * dp, (j - 3.0) * dp, -(k + 0.5) * dp});
  std::vector<std::uint8_t> active(x.size(), 1);
  sph::NeighbourList list;
  list.build(x, active, radius);
  expect_same_lists(list, brute_force(x, active, radius));
  // An interior particle of a cubic lattice has every lattice point within 2.86 spacings:
  // (a, b, c) != 0 with a² + b² + c² < 8.18, that is |.|² = 1, 2, 3, 4, 5, 6, 8: 6 + 12 + 8 + 6 + 24 +
  // 24 + 12 = 92.
  std::size_t most = 0;
  for (std::size_t i = 0; i < x.size(); ++i) most = std::max(most, list.of(i).size());
  EXPECT_EQ(most, 92u);
}

TEST(NeighbourList, RandomCloudWithInactiveAndFarFragmentsMatchesBruteForce) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 20e-6);
  std::vector<Vec3> x;
  for (int n = 0; n < 1500; ++n) x.push_back({u(rng), u(rng) - 10e-6, -u(rng)});
  // Fragments: a pair 0.2 m away (still neighbours of each other), single ones metres away in every
  // direction, and one just outside the list radius of the pair.
  const double radius = 2.9e-6;
  x.push_back({0.2, 0.0, 0.0});
  x.push_back({0.2 + 1e-6, 0.0, 0.0});
  x.push_back({0.2, 0.0, radius + 1e-9});
  x.push_back({-3.0, 2.0, -1.5});
  x.push_back({1.0, -2.5, 2.0});
  std::vector<std::uint8_t> active(x.size(), 1);
  for (std::size_t i = 0; i < x.size(); i += 7) active[i] = 0;  // eroded particles
  sph::NeighbourList list;
  list.build(x, active, radius);
  expect_same_lists(list, brute_force(x, active, radius));
  const std::size_t pair = x.size() - 5;
  if (active[pair] && active[pair + 1]) {
    EXPECT_EQ(list.of(pair).size(), 1u);
  }
  // The cost follows the particles, not the metres-wide box: a few dozen bytes of scratch each
  // (a grid over the box would need ~10^19 cells).
  EXPECT_LT(list.memory_bytes(), 200u * x.size());
}

TEST(NeighbourList, RebuildIsNeededOnlyAfterHalfTheSkin) {
  std::vector<Vec3> x{{0, 0, 0}, {1e-6, 0, 0}};
  std::vector<std::uint8_t> active(2, 1);
  sph::NeighbourList list;
  const double skin = 0.2e-6;
  list.build(x, active, 2.6e-6 + skin);
  const std::vector<std::uint8_t> flags(2, 0);
  x[1].x += 0.49 * skin;
  EXPECT_FALSE(list.needs_rebuild(x, flags, sph::flag_eroded, skin));
  x[1].x += 0.02 * skin;
  EXPECT_TRUE(list.needs_rebuild(x, flags, sph::flag_eroded, skin));
}

TEST(NeighbourList, ParticlesOutOfTheSumsDoNotForceARebuild) {
  std::vector<Vec3> x{{0, 0, 0}, {1e-6, 0, 0}, {2e-6, 0, 0}};
  std::vector<std::uint8_t> active(3, 1);
  sph::NeighbourList list;
  const double skin = 0.2e-6;
  list.build(x, active, 2.6e-6 + skin);
  x[2].x += 100.0 * skin;  // eroded debris flying off
  const std::vector<std::uint8_t> flags{0, sph::flag_fixed, sph::flag_eroded};
  EXPECT_FALSE(list.needs_rebuild(x, flags, sph::flag_eroded, skin));
  x[0].x -= 0.51 * skin;  // a particle still in the sums moves past half the skin
  EXPECT_TRUE(list.needs_rebuild(x, flags, sph::flag_eroded, skin));
}

}  // namespace
