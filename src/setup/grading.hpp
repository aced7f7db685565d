#pragma once
// The graded block of a case ([workpiece.grading], docs/grading.md): where the fine box is and the
// layout of the levels around it (geometry::make_graded_lattice).
//
// The fine box is workpiece.grading.fine_min .. fine_max when given. Otherwise it is the volume the
// grain's cutting part sweeps over the run: at each sample of the path (a quarter fine spacing of
// travel, at most 2000 samples, from t = 0 to the run's end), the extent along ±x and ±y of the part
// of the grain below the block's top (setup::front_along: exact for the sphere, the mesh's vertices
// and edge crossings otherwise) and its lowest point; the union of those boxes, grown by `margin`
// (default geometry::default_margin_smoothing_lengths fine smoothing lengths) on every side and
// clipped to the block. The part above the top is left out: it meets only material that has come up
// out of the fine zone.
#include <cmath>
#include <optional>
#include <span>

#include <vector>

#include "contact/grain_contact.hpp"
#include "core/vec3.hpp"
#include "geometry/fibers.hpp"
#include "geometry/graded_lattice.hpp"
#include "geometry/grain_shapes.hpp"
#include "setup/case.hpp"

namespace scribesph::setup {

struct FineBox {
  Vec3 min, max;           // m, block coordinates
  bool from_grain = false;  // the default: the grain's swept volume grown by the margin
};

// The box swept by the part of the grain below the block's top z = 0 over [0, end_time] (above),
// not grown and not clipped; nullopt when the grain is never below the top.
struct SweptBox {
  Vec3 min, max;
};
std::optional<SweptBox> swept_cut_box(const geometry::GrainGeometry& geometry, const contact::GrainContact& grain,
                                      double end_time, double spacing);

// A grain's shape and path, for its swept volume.
struct GrainCut {
  const geometry::GrainGeometry* geometry;
  const contact::GrainContact* contact;
};

// The case's fine box (above; with several grains, around all their cuts together). Throws
// InputError naming c.source and workpiece.grading.fine_min for a case without a grain and without a
// fine box, or grains that never cut the block.
FineBox fine_box(const Case& c, std::span<const GrainCut> grains, double end_time);
// The same for one grain (none: nullptr).
FineBox fine_box(const Case& c, const geometry::GrainGeometry* geometry, const contact::GrainContact* grain,
                 double end_time);

// The layout of the case's block: make_graded_lattice of the uniform lattice at workpiece.spacing
// around fine_box, with workpiece.grading's levels and layers (one level without a [workpiece.grading]).
geometry::GradedLattice graded_lattice(const Case& c, const FineBox& box);

// A case's fine box and layout as the set-up builds them: the box from workpiece.grading, or from the
// grain's swept cut (the grain built against a stand-in of the block's corners: nothing of the
// uniform block is allocated).
struct GradedLayout {
  FineBox box;
  geometry::GradedLattice lattice;
};
GradedLayout graded_layout(const Case& c);

// Fibres and pores on the levels (docs/grading.md, "Materials on the levels"). The fine level and
// every level that resolves them place the fibres and cut the pores; the first level that does not
// resolve them and every coarser one carry one homogenised material. A level of spacing s resolves
// the fibres when s <= d / min_cells_across (d the fibre diameter), s <= pitch - d (one cube across
// the narrowest matrix gap) and its fibre ratio is within fiber_ratio_tolerance (relative) of the
// fine lattice's over the same cubes; it resolves the pores when s <= pore diameter / min_cells_across.
//
// Which cubes are fibre: on the fine level those whose centre is in a fibre (the uniform block's
// rule). On a coarser level, sampling the centre would miss the fibre volume by 15-30 % at four
// cubes across a fibre, so a cube is fibre when all its fine cells are, matrix when none is, and the
// cubes in between are made fibre in order of their fine cells in a fibre (most first, then the
// centre nearest an axis, then the cube's order) while that brings the level's fibre volume closer
// to the fine lattice's over the same cubes: the two agree to half a cube. A cube is cut by a pore
// when its centre lies in one of the uniform block's pores (geometry::outside_pores).
inline constexpr double min_cells_across = 3.0;

// The level of a particle of smoothing length h on a block whose fine level has fine_h (h = 2^l fine_h).
inline int level_of(double h, double fine_h) { return static_cast<int>(std::lround(std::log2(h / fine_h))); }
inline constexpr double fiber_ratio_tolerance = 0.02;

// The fibre ratio of a level's cubes: by their verdicts and by the fine cells inside them (what the
// uniform block has in the same volume).
struct LevelFiberRatio {
  std::size_t cubes = 0;
  double by_cubes = 0.0;
  double by_fine_cells = 0.0;
};

// The fibre verdict of the cubes of levels 0 .. levels - 1 (1 = fibre), in g.cells' order (0 for the
// coarser cubes), and the fibre ratio of each of levels 1 .. levels - 1 (index: the level; the
// fine level's entry is empty), from the same count of fine cells.
struct FiberCubes {
  std::vector<std::uint8_t> fiber;
  std::vector<LevelFiberRatio> ratios;
};
FiberCubes fiber_cubes(const geometry::FiberLayout& layout, const geometry::GradedLattice& g, int levels);

// How many levels, from the fine one, place the fibres and pores themselves (1 .. g.levels), and
// the fibre verdict of their cubes (empty without fibres). `layout` is null without fibres.
struct LevelPhases {
  int resolved_levels = 1;
  std::vector<std::uint8_t> fiber;
};
LevelPhases level_phases(const WorkpieceSettings& wp, const geometry::FiberLayout* layout,
                         const geometry::GradedLattice& g);

}  // namespace scribesph::setup
