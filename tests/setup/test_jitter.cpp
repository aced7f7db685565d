// Particles displaced off the lattice ([workpiece.jitter], geometry/jitter.hpp): the hash's uniform
// draws (bounds, mean, variance, independence of the coordinates), and the built block: every
// particle within amplitude x its spacing of its site in each coordinate, the bound nearly reached,
// the same seed the same block, another seed another, no table the lattice itself, the coarse
// level's particles displaced by their own (larger) spacing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "geometry/jitter.hpp"
#include "setup/grain_case.hpp"

namespace {
using namespace scribesph;
namespace test = scribesph::testing;

TEST(Jitter, DrawsAreUniformOnMinusOneToOne) {
  // 3 x 200 000 draws: the mean of U(-1, 1) is 0 (standard error 0.0013), of u^2 1/3 (0.0007),
  // of u_x u_y 0 (0.0007) when the coordinates are independent.
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0, cross = 0.0, lo = 1.0, hi = -1.0;
  for (int i = 0; i < n; ++i) {
    const double x = geometry::jitter_unit(42, static_cast<std::uint64_t>(i), 0);
    const double y = geometry::jitter_unit(42, static_cast<std::uint64_t>(i), 1);
    sum += x;
    sum2 += x * x;
    cross += x * y;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.007);
  EXPECT_NEAR(sum2 / n, 1.0 / 3.0, 0.004);
  EXPECT_NEAR(cross / n, 0.0, 0.004);
  EXPECT_GE(lo, -1.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_LT(lo, -0.999);
  EXPECT_GT(hi, 0.999);
  // Neighbouring places and seeds give unrelated draws.
  EXPECT_NE(geometry::jitter_unit(42, 7, 0), geometry::jitter_unit(43, 7, 0));
  EXPECT_NE(geometry::jitter_unit(42, 7, 2), geometry::jitter_unit(42, 8, 2));
}

std::string block(const std::string& extra) {
  return test::grain_block_case("shape = \"sphere\"\nradius = \"5 um\"\ndepth_of_cut = \"1 um\"\n",
                                "end_time = \"1 us\"\n", extra);
}

TEST(Jitter, TheBlocksParticlesStayWithinTheAmplitudeOfTheirSites) {
  const setup::Workpiece lattice = setup::build_workpiece(test::read_test_case(block("")));
  const std::string jitter = "[workpiece.jitter]\namplitude = 0.2\nseed = 5\n";
  const setup::Workpiece a = setup::build_workpiece(test::read_test_case(block(jitter)));
  const setup::Workpiece b = setup::build_workpiece(test::read_test_case(block(jitter)));
  const setup::Workpiece c =
      setup::build_workpiece(test::read_test_case(block("[workpiece.jitter]\namplitude = 0.2\nseed = 6\n")));
  const std::size_t n = lattice.particles.size();
  ASSERT_EQ(a.particles.size(), n);
  double largest = 0.0;
  std::size_t moved_differently = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = a.particles.position[i] - lattice.particles.position[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(d[k]), 0.2 * 2e-6 * (1.0 + 1e-12));
      largest = std::max(largest, std::abs(d[k]));
    }
    EXPECT_EQ(a.particles.position[i], b.particles.position[i]);
    moved_differently += !(a.particles.position[i] == c.particles.position[i]);
    EXPECT_EQ(a.particles.mass[i], lattice.particles.mass[i]);
    EXPECT_EQ(a.particles.flags[i], lattice.particles.flags[i]);
  }
  EXPECT_GT(largest, 0.19 * 2e-6);  // 3 x 2 100 draws: the bound is nearly reached
  EXPECT_EQ(moved_differently, n);
}

TEST(Jitter, AZeroAmplitudeIsTheLatticeAndTheAmplitudeIsBounded) {
  const setup::Workpiece lattice = setup::build_workpiece(test::read_test_case(block("")));
  const setup::Workpiece zero =
      setup::build_workpiece(test::read_test_case(block("[workpiece.jitter]\namplitude = 0.0\n")));
  for (std::size_t i = 0; i < lattice.particles.size(); ++i) {
    EXPECT_EQ(zero.particles.position[i], lattice.particles.position[i]);
  }
  try {
    test::read_test_case(block("[workpiece.jitter]\namplitude = 0.35\n"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("workpiece.jitter.amplitude"), std::string::npos) << e.what();
  }
}

TEST(Jitter, CoarseParticlesMoveByTheirOwnSpacing) {
  const std::string graded = "[workpiece.grading]\nlevels = 2\nlayers = 2\nfine_min = [\"10 um\", \"-6 um\", \"-8 um\"]\n"
                             "fine_max = [\"26 um\", \"6 um\", \"0 um\"]\n";
  const setup::Workpiece lattice = setup::build_workpiece(test::read_test_case(block(graded)));
  const setup::Workpiece a = setup::build_workpiece(
      test::read_test_case(block(graded + "[workpiece.jitter]\namplitude = 0.25\nseed = 3\n")));
  ASSERT_EQ(a.particles.size(), lattice.particles.size());
  double h_fine = lattice.particles.smoothing_length[0];
  for (double h : lattice.particles.smoothing_length) h_fine = std::min(h_fine, h);
  double largest_fine = 0.0, largest_coarse = 0.0;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    const Vec3 d = a.particles.position[i] - lattice.particles.position[i];
    double& largest = lattice.particles.smoothing_length[i] > 1.5 * h_fine ? largest_coarse : largest_fine;
    for (int k = 0; k < 3; ++k) largest = std::max(largest, std::abs(d[k]));
  }
  EXPECT_LE(largest_fine, 0.25 * 2e-6 * (1.0 + 1e-12));
  EXPECT_GT(largest_coarse, 0.25 * 2e-6);
  EXPECT_LE(largest_coarse, 0.25 * 4e-6 * (1.0 + 1e-12));
}

}  // namespace
