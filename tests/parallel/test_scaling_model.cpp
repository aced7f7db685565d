// The scaling model of parallel/scaling_model.hpp (docs/mpi.md, Scaling model): the halo volume
// against the closed-form Minkowski volumes, the continuum cut against Partition::bisect on a
// lattice, the predicted halo against the halo the decomposition really builds, and the time model's
// limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "parallel/bisection.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/scaling_model.hpp"

namespace {
using namespace scribesph;
using parallel::CellBox;
constexpr double pi = std::numbers::pi;

TEST(ScalingModel, HaloVolumeOfAnInteriorCellIsTheMinkowskiShell) {
  // Box a x b x c grown by a ball of radius r: 2r(ab+bc+ca) + pi r^2 (a+b+c) + 4/3 pi r^3.
  const double a = 3.0, b = 2.0, c = 1.5, r = 0.4;
  const CellBox cell{{0, 0, 0}, {a, b, c}};
  const CellBox block{{-10, -10, -10}, {10, 10, 10}};
  const double expected = 2 * r * (a * b + b * c + c * a) + pi * r * r * (a + b + c) + 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(parallel::halo_volume(cell, block, r), expected, 1e-9 * expected);
}

TEST(ScalingModel, HaloVolumeOfACornerCellHasOneOctantOfTheShell) {
  // Three faces on the block's surface: only the shell's part beyond the other three faces.
  const double a = 3.0, b = 2.0, c = 1.5, r = 0.4;
  const CellBox cell{{0, 0, 0}, {a, b, c}};
  const CellBox block{{0, 0, 0}, {10, 10, 10}};
  const double expected = r * (a * b + b * c + c * a) + pi * r * r / 4 * (a + b + c) + pi * r * r * r / 6;
  EXPECT_NEAR(parallel::halo_volume(cell, block, r), expected, 1e-9 * expected);
}

TEST(ScalingModel, HaloVolumeIsClippedWhereTheBlockEndsWithinTheRadius) {
  // The block extends 0.1 beyond the cell's +x face only: a slab 0.1 thick.
  const CellBox cell{{0, 0, 0}, {1, 2, 3}};
  const CellBox block{{0, 0, 0}, {1.1, 2, 3}};
  EXPECT_NEAR(parallel::halo_volume(cell, block, 0.5), 0.1 * 2 * 3, 1e-12);
  // Room 0.1 beyond +x and +y: the two slabs and the edge's quarter disc clipped to 0.1 x 0.1,
  // which the disc of radius 0.5 covers entirely.
  const CellBox corner{{0, 0, 0}, {1.1, 2.1, 3}};
  EXPECT_NEAR(parallel::halo_volume(cell, corner, 0.5), 0.1 * 2 * 3 + 0.1 * 1 * 3 + 0.01 * 3, 1e-12);
}

std::vector<Vec3> lattice(int nx, int ny, int nz) {
  std::vector<Vec3> x;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) x.push_back(Vec3{i + 0.5, j + 0.5, k + 0.5});
  return x;
}

TEST(ScalingModel, ContinuumCutMatchesTheBisectionOfALattice) {
  const int nx = 40, ny = 24, nz = 12;
  const std::vector<Vec3> x = lattice(nx, ny, nz);
  for (const int ranks : {2, 3, 4, 5, 8, 16}) {
    const parallel::Partition p = parallel::Partition::bisect(x, ranks);
    const std::vector<CellBox> cells = parallel::continuum_cut({0, 0, 0}, {nx, ny, nz}, ranks);
    for (int r = 0; r < ranks; ++r) {
      // The lattice cut lies on a plane between particle rows: within one spacing of the continuum's.
      for (int k = 0; k < 3; ++k) {
        const double lo = std::max(p.cell(r).lo[k], 0.0), hi = std::min(p.cell(r).hi[k], double(k == 0 ? nx : k == 1 ? ny : nz));
        EXPECT_NEAR(lo, cells[static_cast<std::size_t>(r)].lo[k], 1.0) << ranks << " ranks, part " << r << ", axis " << k;
        EXPECT_NEAR(hi, cells[static_cast<std::size_t>(r)].hi[k], 1.0) << ranks << " ranks, part " << r << ", axis " << k;
      }
    }
  }
}

TEST(ScalingModel, PredictedHaloMatchesTheDecompositionsHalo) {
  // The demo's proportions at a coarse lattice, the list radius of h = 1.3 s, skin 10 %.
  const int nx = 40, ny = 24, nz = 12;
  const std::vector<Vec3> x = lattice(nx, ny, nz);
  const std::vector<std::uint8_t> active(x.size(), 1);
  const double radius = 2.0 * 1.3 * 1.1;
  for (const int ranks : {2, 4, 8, 16}) {
    const parallel::Partition p = parallel::Partition::bisect(x, ranks);
    double real = 0.0;
    for (int r = 0; r < ranks; ++r) real += static_cast<double>(parallel::arrange(p, r, x, active, radius).halo.size());
    real /= ranks;
    parallel::ScalingInputs in;
    in.block_lo = {0, 0, 0};
    in.block_hi = {nx, ny, nz};
    in.particles = static_cast<double>(x.size());
    in.list_radius = radius;
    in.rate_per_thread = 1e6;
    in.steps = 1;
    const parallel::ScalingEstimate e = parallel::estimate_scaling(in, ranks, 1);
    // Within r = 2.86 of a cut between rows the lattice has 3 rows, the continuum 2.86: about 5 %
    // fewer (measured: 3-5 % for 2-16 ranks).
    EXPECT_LT(e.mean_halo, real) << ranks;
    EXPECT_NEAR(e.mean_halo / real, 2.86 / 3.0, 0.03) << ranks << " ranks: model " << e.mean_halo << ", real " << real;
  }
}

TEST(ScalingModel, OneRankIsTheSerialRun) {
  parallel::ScalingInputs in;
  in.block_lo = {0, 0, 0};
  in.block_hi = {4e-5, 4e-5, 2e-5};
  in.particles = 1e6;
  in.steps = 1e4;
  in.list_radius = 3e-6;
  in.rate_per_thread = 2e6;
  in.halo_bytes_per_particle = 200;
  const parallel::ScalingEstimate one = parallel::estimate_scaling(in, 1, 1);
  EXPECT_DOUBLE_EQ(one.wall_s, 1e6 * 1e4 / 2e6);
  EXPECT_DOUBLE_EQ(one.max_halo, 0.0);
  EXPECT_DOUBLE_EQ(one.efficiency, 1.0);
  const parallel::ScalingEstimate many = parallel::estimate_scaling(in, 64, 2);
  EXPECT_LT(many.wall_s, one.wall_s / 64);
  EXPECT_GT(many.wall_s, one.wall_s / 128);  // the halo and the collectives cost something
  EXPECT_LT(many.efficiency, 1.0);
  EXPECT_GT(many.max_neighbours, 0);
}

}  // namespace
