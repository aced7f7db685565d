// The groove a run leaves (driver/groove.hpp), on blocks whose groove is cut by hand: the stations
// along the clipped path, the surface depth, width and area of a rectangular groove, the damaged
// depth below it, pile-up, and a coarse particle's larger reach.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "driver/groove.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::driver;

TEST(Groove, StationsLieAtQuartersOfThePathInsideTheBlock) {
  // From 5 um before the front face to 30 um, in a 20 um long block: the groove is x = 0 .. 20 um.
  const std::vector<GrooveStation> s = groove_stations({-5e-6, 1e-6, -2e-6}, {30e-6, 1e-6, -2e-6}, 20e-6, 10e-6);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[0].point.x, 5e-6, 1e-18);
  EXPECT_NEAR(s[1].point.x, 10e-6, 1e-18);
  EXPECT_NEAR(s[2].point.x, 15e-6, 1e-18);
  EXPECT_NEAR(s[1].point.y, 1e-6, 1e-18);
  EXPECT_EQ(s[1].point.z, 0.0);
  EXPECT_EQ(s[1].along, (Vec3{1, 0, 0}));
  EXPECT_EQ(s[1].across, (Vec3{0, 1, 0}));
  // A path that misses the block has no stations; an indentation has its one point three times.
  EXPECT_TRUE(groove_stations({-5e-6, 20e-6, 0}, {30e-6, 20e-6, 0}, 20e-6, 10e-6).empty());
  const std::vector<GrooveStation> indent = groove_stations({4e-6, 0, 0}, {4e-6, 0, -3e-6}, 20e-6, 10e-6);
  ASSERT_EQ(indent.size(), 3u);
  EXPECT_EQ(indent[2].point, (Vec3{4e-6, 0, 0}));
}

// A 20 x 21 x 10 block at 1 um (y = -10 .. 10 um, particle centres on the half-microns in x and z),
// with the particles of |y| <= 2 um and z > -3 um eroded (a groove 5 um wide, 3 um deep), and those
// below the groove down to z = -5 um damaged with D = 0.6.
sph::Particles grooved_block(double h) {
  sph::Particles p;
  p.resize(20 * 21 * 10);
  std::size_t n = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = -10; j <= 10; ++j)
      for (int k = 0; k < 10; ++k, ++n) {
        p.position[n] = {(i + 0.5) * 1e-6, j * 1e-6, -(k + 0.5) * 1e-6};
        p.smoothing_length[n] = h;
        p.flags[n] = (std::abs(j) <= 2 && k < 3) ? sph::flag_eroded : 0;
        p.state[n].damage = (std::abs(j) <= 2 && k >= 3 && k < 5) ? 0.6 : 0.0;
      }
  return p;
}

TEST(Groove, ARectangularGrooveHasItsWidthDepthAreaAndDamagedDepth) {
  const double h = 1.2e-6;
  const sph::Particles p = grooved_block(h);
  const GrooveStation s = groove_stations({-2e-6, 0, 0}, {22e-6, 0, 0}, 20e-6, 21e-6)[1];
  const GrooveBins bins = groove_bins(p, p.size(), s, 1e-6, h, 12e-6);
  const GrooveFigures f = groove_figures(bins);
  EXPECT_NEAR(f.depth, 3e-6, 1e-15);         // the top of the layer at z = -3.5 um: -3.5 + 0.5
  EXPECT_NEAR(f.width, 5e-6, 1e-15);         // bins y = -2 .. 2 um
  EXPECT_NEAR(f.area, 5 * 3e-6 * 1e-6, 1e-21);
  EXPECT_NEAR(f.damaged_depth, 5e-6, 1e-15);  // the bottom of the layer at z = -4.5 um
  const std::string csv = groove_csv({bins});
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "station,x_m,y_m,across_m,surface_depth_m,damaged_depth_m");
  // 21 bins with particles (y = -10 .. 10), the others empty and left out.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 22);
  EXPECT_NE(csv.find("\n1,1e-05,0,0,3e-06,5e-06\n"), std::string::npos) << csv;
}

TEST(Groove, PileUpIsANegativeDepthAndCoarseParticlesReachFurther) {
  const double h = 1.2e-6;
  sph::Particles p = grooved_block(h);
  // A particle pushed up 1 um at y = 5 um: the surface there is 1 um above z = 0.
  std::size_t lifted = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.position[i].x - 10.5e-6) < 1e-9 && std::abs(p.position[i].y - 5e-6) < 1e-9 &&
        std::abs(p.position[i].z + 0.5e-6) < 1e-9)
      lifted = i;
  }
  p.position[lifted].z += 1e-6;
  const GrooveStation s = groove_stations({-2e-6, 0, 0}, {22e-6, 0, 0}, 20e-6, 21e-6)[1];
  GrooveBins bins = groove_bins(p, p.size(), s, 1e-6, h, 12e-6);
  EXPECT_NEAR(-bins.surface[static_cast<std::size_t>(5 - bins.first)], -1e-6, 1e-15);
  // The same block read as a level twice as coarse (h twice the fine one): each particle reaches
  // a whole spacing up, the groove's floor 0.5 um higher.
  bins = groove_bins(grooved_block(2 * h), 20 * 21 * 10, s, 1e-6, h, 12e-6);
  EXPECT_NEAR(groove_figures(bins).depth, 2.5e-6, 1e-15);
}

TEST(Groove, ACoarseLevelCoversEveryBinItsCellsCover) {
  // A graded block's surface beside the fine box: a layer of 2 um cubes (their centres 1 um down, at
  // odd y) over 4 um cubes (centres 4 um down, at y = -8, -4, .., 8), binned at the fine 1 um. Each
  // cube stands for its cell: the 2 um cubes cover every bin from y = -10 to 9 with their top at
  // z = 0, so no bin reads the deeper cubes' top as a groove (which a bin per nearest centre did:
  // the bins at y = -8, -4, 0, 4, 8 held only a 4 um cube, a groove 2 um deep and 17 um wide).
  const double h = 1.2e-6;
  sph::Particles p;
  p.resize(10 + 5);
  std::size_t n = 0;
  for (int j = -9; j <= 9; j += 2, ++n) {
    p.position[n] = {10e-6, j * 1e-6, -1e-6};
    p.smoothing_length[n] = 2 * h;
  }
  for (int j = -8; j <= 8; j += 4, ++n) {
    p.position[n] = {11.5e-6, j * 1e-6, -4e-6};  // 1.5 um off the station: inside its 2 um half-cell
    p.smoothing_length[n] = 4 * h;
  }
  const GrooveStation s = groove_stations({-2e-6, 0, 0}, {22e-6, 0, 0}, 20e-6, 21e-6)[1];
  const GrooveBins bins = groove_bins(p, p.size(), s, 1e-6, h, 12e-6);
  for (int y = -10; y <= 9; ++y) {
    EXPECT_NEAR(bins.surface[static_cast<std::size_t>(y - bins.first)], 0.0, 1e-15) << "y = " << y << " um";
  }
  const GrooveFigures f = groove_figures(bins);
  EXPECT_NEAR(f.depth, 0.0, 1e-15);
  EXPECT_EQ(f.width, 0.0);
}

}  // namespace
