// The graded block's layout (geometry/graded_lattice.hpp, docs/grading.md): the cubes tile the fine
// lattice exactly (each fine cell in one cube), the fine box is fine, neighbouring cubes differ by at
// most one level, one level is the uniform lattice itself, and the counts of a small case by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "geometry/graded_lattice.hpp"

namespace {
using namespace scribesph;
using geometry::GradedCell;
using geometry::GradedLattice;

// Which cube covers each fine cell (index into cells), -1 for none; fails the test on an overlap.
std::vector<std::int64_t> coverage(const GradedLattice& g) {
  const geometry::Lattice& f = g.fine;
  std::vector<std::int64_t> owner(f.size(), -1);
  for (std::size_t c = 0; c < g.cells.size(); ++c) {
    const GradedCell& cell = g.cells[c];
    const std::uint32_t side = 1u << cell.level;
    for (std::uint32_t d = cell.d; d < cell.d + side; ++d)
      for (std::uint32_t j = cell.j; j < cell.j + side; ++j)
        for (std::uint32_t i = cell.i; i < cell.i + side; ++i) {
          EXPECT_TRUE(i < f.nx && j < f.ny && d < f.nz) << "cube " << c << " leaves the block";
          if (!(i < f.nx && j < f.ny && d < f.nz)) continue;
          const std::size_t at = i + f.nx * (j + f.ny * d);
          EXPECT_EQ(owner[at], -1) << "fine cell (" << i << ", " << j << ", " << d << ") in two cubes";
          owner[at] = static_cast<std::int64_t>(c);
        }
  }
  return owner;
}

// The largest level difference between cubes that share a face, an edge or a corner.
int largest_jump(const GradedLattice& g, const std::vector<std::int64_t>& owner) {
  const geometry::Lattice& f = g.fine;
  int jump = 0;
  for (std::size_t d = 0; d < f.nz; ++d)
    for (std::size_t j = 0; j < f.ny; ++j)
      for (std::size_t i = 0; i < f.nx; ++i) {
        const int here = g.cells[static_cast<std::size_t>(owner[i + f.nx * (j + f.ny * d)])].level;
        for (int dd = -1; dd <= 1; ++dd)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const std::int64_t a = static_cast<std::int64_t>(i) + di, b = static_cast<std::int64_t>(j) + dj,
                                 c = static_cast<std::int64_t>(d) + dd;
              if (a < 0 || b < 0 || c < 0 || a >= static_cast<std::int64_t>(f.nx) ||
                  b >= static_cast<std::int64_t>(f.ny) || c >= static_cast<std::int64_t>(f.nz))
                continue;
              const std::size_t at = static_cast<std::size_t>(a) + f.nx * (static_cast<std::size_t>(b) + f.ny * static_cast<std::size_t>(c));
              jump = std::max(jump, std::abs(here - g.cells[static_cast<std::size_t>(owner[at])].level));
            }
      }
  return jump;
}

TEST(GradedLattice, OneLevelIsTheUniformLattice) {
  const geometry::Lattice f = geometry::make_lattice({7e-6, 6e-6, 5e-6}, 1e-6);
  const GradedLattice g = geometry::make_graded_lattice(f, 1, {2e-6, -1e-6, -2e-6}, {4e-6, 1e-6, 0}, 4);
  const std::vector<Vec3> uniform = geometry::positions(f);
  ASSERT_EQ(g.size(), uniform.size());
  for (std::size_t k = 0; k < uniform.size(); ++k) {
    const Vec3 x = g.centre(g.cells[k]);
    EXPECT_TRUE(x.x == uniform[k].x && x.y == uniform[k].y && x.z == uniform[k].z) << k;  // the same bits
  }
  EXPECT_EQ(g.cells_per_level, std::vector<std::size_t>{uniform.size()});
}

TEST(GradedLattice, CubesTileTheFineLatticeAndKeepTheFineBoxFine) {
  // A block that is no whole number of coarsest cubes (37 x 30 x 19 at 1 um, 3 levels: 4 um cubes)
  // with the fine box at the top of the front half.
  const geometry::Lattice f = geometry::make_lattice({37e-6, 30e-6, 19e-6}, 1e-6);
  const Vec3 lo{3e-6, -4e-6, -3e-6}, hi{15e-6, 4e-6, 0};
  const GradedLattice g = geometry::make_graded_lattice(f, 3, lo, hi, 2);
  const std::vector<std::int64_t> owner = coverage(g);
  EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0) << "fine cells in no cube";
  // Volume: sum of 8^level over the cubes is the fine cell count.
  std::size_t volume = 0;
  for (const GradedCell& c : g.cells) volume += std::size_t{1} << (3 * c.level);
  EXPECT_EQ(volume, f.size());
  // Every fine cell the box overlaps is a level-0 cube.
  for (std::size_t d = 0; d < f.nz; ++d)
    for (std::size_t j = 0; j < f.ny; ++j)
      for (std::size_t i = 0; i < f.nx; ++i) {
        const Vec3 x = f.position(i, j, f.nz - 1 - d);
        const bool in_box = x.x > lo.x && x.x < hi.x && x.y > lo.y && x.y < hi.y && x.z > lo.z && x.z < hi.z;
        if (in_box) {
          EXPECT_EQ(g.cells[static_cast<std::size_t>(owner[i + f.nx * (j + f.ny * d)])].level, 0);
        }
      }
  // 37 = 9 x 4 + 1 and 19 = 4 x 4 + 3: the back and bottom faces get finer layers, which without the
  // balance pass would sit against 4 um cubes.
  EXPECT_LE(largest_jump(g, owner), 1);
  std::printf("37 x 30 x 19 at 1 um, 3 levels: %zu, %zu, %zu cubes (%zu particles; uniform %zu)\n",
              g.cells_per_level[0], g.cells_per_level[1], g.cells_per_level[2], g.size(), f.size());
  // All three levels are used and the graded block is far smaller than the uniform one.
  ASSERT_EQ(g.cells_per_level.size(), 3u);
  for (const std::size_t count : g.cells_per_level) EXPECT_GT(count, 0u);
  EXPECT_LT(g.size(), f.size() / 2);
  // Ordered as the uniform lattice: by the lowest fine layer from the bottom, then j, then i.
  for (std::size_t k = 1; k < g.size(); ++k) {
    const GradedCell &a = g.cells[k - 1], &b = g.cells[k];
    const auto bottom = [&](const GradedCell& c) { return static_cast<std::int64_t>(f.nz) - c.d - (1 << c.level); };
    EXPECT_TRUE(bottom(a) < bottom(b) || (bottom(a) == bottom(b) && (a.j < b.j || (a.j == b.j && a.i < b.i)))) << k;
  }
}

TEST(GradedLattice, TwoLevelsByHand) {
  // 16 x 16 x 8 fine cells, fine box the 4 x 4 x 2 cells at the top middle: i 6..9, j 6..9, d 0..1
  // (already on even indices). Two levels: R_0 is that box; every 2-cube outside it is a level-1
  // cube: 4 x 4 x 2 = 32 fine cells, and (16 x 16 x 8 - 32) / 8 = 252 coarse cubes.
  const geometry::Lattice f = geometry::make_lattice({16e-6, 16e-6, 8e-6}, 1e-6);
  const GradedLattice g = geometry::make_graded_lattice(f, 2, {6e-6, -2e-6, -2e-6}, {10e-6, 2e-6, 0}, 2);
  EXPECT_EQ(g.cells_per_level, (std::vector<std::size_t>{32, 252}));
  // A coarse cube's centre sits at the centre of its 2 x 2 x 2 fine cells: the one at the block's
  // front-left-top corner is at (1, -7, -1) um.
  const auto corner = std::find_if(g.cells.begin(), g.cells.end(),
                                   [](const GradedCell& c) { return c.i == 0 && c.j == 0 && c.d == 0; });
  ASSERT_NE(corner, g.cells.end());
  EXPECT_EQ(corner->level, 1);
  const Vec3 x = g.centre(*corner);
  EXPECT_NEAR(x.x, 1e-6, 1e-18);
  EXPECT_NEAR(x.y, -7e-6, 1e-18);
  EXPECT_NEAR(x.z, -1e-6, 1e-18);
  EXPECT_DOUBLE_EQ(g.spacing(1), 2e-6);
}

TEST(GradedLattice, BadSettingsNameTheirKey) {
  const geometry::Lattice f = geometry::make_lattice({16e-6, 16e-6, 8e-6}, 1e-6);
  auto message = [&](int levels, Vec3 lo, Vec3 hi, int layers) {
    try {
      (void)geometry::make_graded_lattice(f, levels, lo, hi, layers);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const Vec3 lo{6e-6, -2e-6, -2e-6}, hi{10e-6, 2e-6, 0};
  EXPECT_NE(message(0, lo, hi, 2).find("workpiece.grading.levels"), std::string::npos);
  // 5 levels: 16 um cubes in an 8 um thick block.
  EXPECT_NE(message(5, lo, hi, 2).find("workpiece.grading.levels: 5 levels make the coarsest cubes 16 um"),
            std::string::npos);
  EXPECT_NE(message(2, lo, hi, 1).find("workpiece.grading.layers"), std::string::npos);
  EXPECT_NE(message(2, {30e-6, 0, -1e-6}, {40e-6, 1e-6, 0}, 2).find("workpiece.grading.fine_min"),
            std::string::npos);
  EXPECT_NE(message(2, hi, lo, 2).find("workpiece.grading.fine_min"), std::string::npos);
}

}  // namespace
