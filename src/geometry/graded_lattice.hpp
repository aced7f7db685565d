#pragma once
// A graded block (docs/grading.md, "The layout"): the fine lattice of the uniform block at the fine
// spacing s0 (geometry::Lattice), partitioned into cubes of 2^l x 2^l x 2^l fine cells, level l from
// 0 (fine) to levels - 1, fine near the grain and doubling outward.
//
// Fine indices are counted from the top-front-left corner: i from the front face x = 0, j from the
// left face y = -Ly/2, d (depth) down from the top z = 0. A level-l cube starts at multiples of 2^l
// in all three, so coarse cubes align with the faces the grain meets. The regions
//   R_0 = the fine box (fine indices), snapped outward to multiples of 2,
//   R_l = snap_out(grow(R_{l-1}, layers * 2^l), 2^(l+1)),   l = 1 .. L-1,   R_L = everything,
// decide the levels: a level-l cube is used where it lies outside R_{l-1} (wholly, since R_{l-1} is
// snapped to multiples of 2^l) and inside the block; a cube that crosses the block's back, right or
// bottom face is split into the next level, recursively. A balance pass then splits any cube with a
// neighbour (across a face, an edge or a corner) more than one level finer, so that neighbouring
// cubes differ by at most one level. The cubes tile the fine lattice exactly: each fine cell is in
// one cube.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "geometry/lattice.hpp"

namespace scribesph::geometry {

struct GradedCell {
  std::uint32_t i = 0, j = 0, d = 0;  // the cube's first fine indices (front, left, top corner)
  std::uint8_t level = 0;             // its side is 2^level fine cells

  friend bool operator==(const GradedCell&, const GradedCell&) = default;
};

struct GradedLattice {
  Lattice fine;
  int levels = 1;
  // Ordered as the uniform lattice orders its particles: by the cube's lowest fine layer (bottom
  // first), then j, then i of its corner; at levels = 1, exactly geometry::positions' order.
  std::vector<GradedCell> cells;
  std::vector<std::size_t> cells_per_level;  // index: the level

  std::size_t size() const { return cells.size(); }
  double spacing(int level) const;
  // The cube's centre, where its particle sits.
  Vec3 centre(const GradedCell& c) const;
};

// The graded block of `fine` with `levels` levels around the fine box [fine_min, fine_max] (m, block
// coordinates), each level keeping at least `layers` of its own layers around the finer one.
// Throws InputError naming workpiece.grading.levels (below 1, or a coarsest cube larger than the
// block's thinnest side), workpiece.grading.fine_min (a box that holds no fine cell of the block) or
// workpiece.grading.layers (below 2).
GradedLattice make_graded_lattice(const Lattice& fine, int levels, const Vec3& fine_min, const Vec3& fine_max,
                                  int layers);

}  // namespace scribesph::geometry
