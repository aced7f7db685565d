// Fibre layouts: the paper's 61.1 % fibre ratio at 1 um, hexagonal packing, orientation by vector,
// and the validation of bad fibre settings.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "geometry/fibers.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::geometry;

const Lattice& paper_block() {
  static const Lattice lattice = make_lattice({119e-6, 120e-6, 68e-6}, 1e-6);
  return lattice;
}

FiberSettings paper_fibers(FiberOrientation orientation) {
  FiberSettings s;
  s.material = "fiber";
  s.orientation = orientation;
  return s;
}

TEST(Fibers, PaperTransversalRatioIs611Percent) {
  const FiberLayout layout = make_fiber_layout(paper_fibers(FiberOrientation::transversal), paper_block());
  const double ratio = fiber_ratio(layout, paper_block());
  EXPECT_NEAR(ratio, 0.611, 0.005) << ratio;
  // 119 x 68 um is 7 x 4 whole cells: 28 fibres of 177 particles each.
  EXPECT_EQ(std::lround(ratio * paper_block().size()), 28L * 177 * 120);
}

TEST(Fibers, PaperNormalRatioIs611Percent) {
  const FiberLayout layout = make_fiber_layout(paper_fibers(FiberOrientation::normal), paper_block());
  const double ratio = fiber_ratio(layout, paper_block());
  EXPECT_NEAR(ratio, 0.611, 0.005) << ratio;
  // 7 x 7 whole fibres in the 119 x 120 um cross-section.
  EXPECT_EQ(std::lround(ratio * paper_block().size()), 49L * 177 * 68);
}

TEST(Fibers, TransversalTopRowJustBelowSurface) {
  const FiberLayout layout = make_fiber_layout(paper_fibers(FiberOrientation::transversal), paper_block());
  EXPECT_NEAR(layout.reference.z, -8.5e-6, 1e-12);
  EXPECT_NEAR(layout.reference.x, 59.5e-6, 1e-12);
  // Top particle layer (z = -0.5 um) is matrix; the next one down cuts the top fibres.
  const Lattice& l = paper_block();
  bool top_layer_fiber = false, second_layer_fiber = false;
  for (std::size_t i = 0; i < l.nx; ++i) {
    top_layer_fiber |= layout.contains(l.position(i, 0, l.nz - 1));
    second_layer_fiber |= layout.contains(l.position(i, 0, l.nz - 2));
  }
  EXPECT_FALSE(top_layer_fiber);
  EXPECT_TRUE(second_layer_fiber);
  // 15 particles across a fibre along x through its axis.
  int across = 0;
  for (std::size_t i = 0; i < l.nx; ++i) {
    const Vec3 p = l.position(i, 0, 59);  // z = -8.5 um, the axis height
    if (layout.contains(p) && std::abs(p.x - 59.5e-6) < 8e-6) ++across;
  }
  EXPECT_EQ(across, 15);
}

TEST(Fibers, HexagonalAreaRatio) {
  FiberSettings s = paper_fibers(FiberOrientation::normal);
  s.packing = FiberPacking::hexagonal;
  s.diameter = 10e-6;
  s.pitch = 12e-6;
  const double expected = std::numbers::pi * 100.0 / (2.0 * std::sqrt(3.0) * 144.0);
  EXPECT_NEAR(nominal_fiber_ratio(s), expected, 1e-12);
  // A thin slab of many cells at a fine spacing: 20 x 12 rectangular hexagonal cells (12 x 20.78 um).
  const Lattice slab = make_lattice({240e-6, 12 * 12e-6 * std::sqrt(3.0), 0.25e-6}, 0.25e-6);
  const double ratio = fiber_ratio(make_fiber_layout(s, slab), slab);
  EXPECT_NEAR(ratio, expected, 0.005) << ratio;
}

TEST(Fibers, HexagonalNeighboursAtOnePitch) {
  FiberSettings s = paper_fibers(FiberOrientation::normal);
  s.packing = FiberPacking::hexagonal;
  const FiberLayout layout = make_fiber_layout(s, paper_block());
  const Vec3 r = layout.reference;
  EXPECT_NEAR(layout.distance_to_nearest_axis(r + 17e-6 * layout.u), 0.0, 1e-12);
  const Vec3 up_right = r + 8.5e-6 * layout.u + 17e-6 * std::sqrt(3.0) / 2.0 * layout.v;
  EXPECT_NEAR(layout.distance_to_nearest_axis(up_right), 0.0, 1e-12);
  EXPECT_NEAR(layout.distance_to_nearest_axis(r + 17e-6 * std::sqrt(3.0) / 2.0 * layout.v), 8.5e-6, 1e-12);
}

TEST(Fibers, VectorOrientationMatchesNamedOnes) {
  const Lattice lattice = make_lattice({40e-6, 40e-6, 30e-6}, 1e-6);
  const auto points = positions(lattice);
  struct Case {
    FiberOrientation named;
    Vec3 axis;
  };
  for (const Case c :
       {Case{FiberOrientation::transversal, {0, 1, 0}}, Case{FiberOrientation::normal, {0, 0, 1}},
        Case{FiberOrientation::longitudinal, {1, 0, 0}}}) {
    FiberSettings named = paper_fibers(c.named);
    FiberSettings vector = paper_fibers(FiberOrientation::vector);
    vector.axis = c.axis;
    EXPECT_EQ(fiber_mask(make_fiber_layout(named, lattice), points),
              fiber_mask(make_fiber_layout(vector, lattice), points));
  }
}

TEST(Fibers, OrientationDecidesTheAxis) {
  const Lattice lattice = make_lattice({40e-6, 40e-6, 30e-6}, 1e-6);
  const auto transversal = make_fiber_layout(paper_fibers(FiberOrientation::transversal), lattice);
  EXPECT_EQ(transversal.axis, (Vec3{0, 1, 0}));
  EXPECT_EQ(transversal.u, (Vec3{1, 0, 0}));
  EXPECT_EQ(transversal.v, (Vec3{0, 0, 1}));
  const auto normal = make_fiber_layout(paper_fibers(FiberOrientation::normal), lattice);
  EXPECT_EQ(normal.u, (Vec3{1, 0, 0}));
  EXPECT_EQ(normal.v, (Vec3{0, 1, 0}));
  // An oblique axis: still an orthonormal frame, and points along the axis keep their membership.
  FiberSettings oblique = paper_fibers(FiberOrientation::vector);
  oblique.axis = normalized(Vec3{1, 1, 1});
  const auto layout = make_fiber_layout(oblique, lattice);
  EXPECT_NEAR(dot(layout.u, layout.v), 0.0, 1e-12);
  EXPECT_NEAR(dot(layout.u, layout.axis), 0.0, 1e-12);
  EXPECT_NEAR(norm(cross(layout.u, layout.v)), 1.0, 1e-12);
  const Vec3 p{10e-6, 3e-6, -7e-6};
  EXPECT_EQ(layout.contains(p), layout.contains(p + 23e-6 * layout.axis));
}

TEST(Fibers, OffsetShiftsTheArray) {
  FiberSettings s = paper_fibers(FiberOrientation::transversal);
  const auto base = make_fiber_layout(s, paper_block());
  s.offset = {2e-6, -1e-6};
  const auto shifted = make_fiber_layout(s, paper_block());
  EXPECT_NEAR(norm(shifted.reference - base.reference - Vec3{2e-6, 0, -1e-6}), 0.0, 1e-15);
}

std::string message_of(const FiberSettings& s) {
  try {
    validate(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Fibers, BadSettingsAreInputErrors) {
  FiberSettings s = paper_fibers(FiberOrientation::transversal);
  s.diameter = 18e-6;  // > pitch 17 um
  EXPECT_NE(message_of(s).find("workpiece.fibers.diameter"), std::string::npos) << message_of(s);
  s.diameter = 0.0;
  EXPECT_NE(message_of(s).find("workpiece.fibers.diameter"), std::string::npos);
  s = paper_fibers(FiberOrientation::transversal);
  s.pitch = -1e-6;
  EXPECT_NE(message_of(s).find("workpiece.fibers.pitch"), std::string::npos);
  s = paper_fibers(FiberOrientation::vector);
  s.axis = {0, 0, 0};
  EXPECT_NE(message_of(s).find("workpiece.fibers.orientation"), std::string::npos);
  s.axis = {1, 1, 0};
  EXPECT_NE(message_of(s).find("not a unit vector"), std::string::npos);
  s.axis = {NAN, 0, 1};
  EXPECT_NE(message_of(s).find("workpiece.fibers.orientation"), std::string::npos);
  s = paper_fibers(FiberOrientation::transversal);
  s.diameter = s.pitch;  // touching fibres are allowed
  EXPECT_EQ(message_of(s), "");
  EXPECT_NO_THROW(make_fiber_layout(paper_fibers(FiberOrientation::vector), paper_block()));
}

}  // namespace

// count_in_fibers must give exactly what a test of every particle gives, for the named orientations
// (rows parallel to the fibres), tilted vectors (rows crossing many fibres), both packings,
// touching fibres (diameter = pitch) and diameters that put particles exactly on fibre surfaces
// (15 um fibres at 0.5 um spacing: offsets (4.5, 6) um from an axis are at 7.5 um).
TEST(Fibers, CountInFibersEqualsTheParticleByParticleCount) {
  auto brute_force = [](const FiberLayout& layout, const Lattice& lattice) {
    std::size_t inside = 0;
    for (std::size_t k = 0; k < lattice.nz; ++k)
      for (std::size_t j = 0; j < lattice.ny; ++j)
        for (std::size_t i = 0; i < lattice.nx; ++i) inside += layout.contains(lattice.position(i, j, k));
    return inside;
  };
  const Lattice blocks[] = {make_lattice({40e-6, 36e-6, 30e-6}, 0.5e-6), make_lattice({61e-6, 23e-6, 47e-6}, 1e-6)};
  const Vec3 axes[] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, normalized(Vec3{1, 1, 0}), normalized(Vec3{0.3, 0.2, 0.93}),
                       normalized(Vec3{1, 1e-9, 0}), normalized(Vec3{-0.5, 0.7, -0.2})};
  int cases = 0;
  for (const Lattice& lattice : blocks)
    for (const FiberPacking packing : {FiberPacking::square, FiberPacking::hexagonal})
      for (const double diameter : {15e-6, 17e-6, 6.3e-6})
        for (const Vec3& axis : axes) {
          FiberSettings s = paper_fibers(FiberOrientation::vector);
          s.axis = axis;
          s.packing = packing;
          s.diameter = diameter;
          s.offset = {0.37e-6 * (cases % 3), 0.0};
          const FiberLayout layout = make_fiber_layout(s, lattice);
          const std::size_t expected = brute_force(layout, lattice);
          EXPECT_EQ(count_in_fibers(layout, lattice), expected)
              << "spacing " << lattice.spacing << " packing " << static_cast<int>(packing) << " d " << diameter
              << " axis " << axis.x << " " << axis.y << " " << axis.z;
          EXPECT_GT(expected, 0u);
          ++cases;
        }
  EXPECT_EQ(cases, 84);
}
