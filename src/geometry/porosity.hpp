#pragma once
// Porosity: spherical pores cut out of the lattice, reproducible by seed.
//
// Pores of one diameter are placed one after another at centres drawn uniformly in the block from a
// std::mt19937_64 seeded with settings.seed; every particle whose centre lies strictly within a pore
// radius of the pore centre is removed. Pores may overlap each other; only newly removed particles
// count. Placement stops as soon as the removed fraction of the particles (on a cubic lattice, the
// removed volume fraction) reaches settings.volume_fraction, so it overshoots by less than one pore.
//
// Where a centre may lie (settings.location):
//   anywhere  - anywhere in the block;
//   matrix    - the whole pore in the matrix: centre at least a pore radius outside every fibre
//               (without fibres, the whole block is matrix);
//   interface - centre within a pore radius of a fibre surface, so the pore cuts the fibre-matrix
//               interface (needs fibres).
// Uniform numbers are made from the generator's raw 64-bit output (not std::uniform_real_distribution,
// whose algorithm differs between standard libraries), so a seed gives the same pores everywhere.
#include <cstdint>
#include <vector>

#include "geometry/fibers.hpp"
#include "geometry/lattice.hpp"
#include "geometry/settings.hpp"

namespace scribesph::geometry {

struct PorosityResult {
  std::vector<std::uint8_t> keep;  // 1 = particle stays, in lattice order
  std::size_t removed = 0;         // particles removed
  std::size_t pores = 0;           // pores placed
  double removed_fraction = 0.0;   // removed / all particles
  std::vector<Vec3> centres;       // of the pores placed, in order
};

// Throws InputError naming workpiece.porosity.<key>: volume_fraction outside [0, 0.9], a pore
// diameter not positive or below the particle spacing (a pore that can miss every particle), location
// interface without fibres, or a target that cannot be reached (no admissible place for a pore found
// in many attempts, e.g. pores too large for the matrix gaps).
// `fibers` may be null (no fibres).
PorosityResult make_pores(const PorositySettings& settings, const Lattice& lattice,
                          const FiberLayout* fibers);

// 1 for the points outside every pore of `centres` (diameter `diameter`), 0 for those whose centre
// lies strictly within a pore radius of one: make_pores' test, for points off the lattice (a graded
// block's cubes, docs/grading.md).
std::vector<std::uint8_t> outside_pores(const std::vector<Vec3>& centres, double diameter,
                                        const std::vector<Vec3>& points);

// What make_pores removes, counted without a flag per particle: the same pores from the same draws
// (and the same errors), each pore's newly removed particles found by testing them against the
// earlier pores near it, which are kept in a hash of cells. Memory grows with the pores, not with
// the particles: about 40 bytes a pore. After `max_pores` pores (when the target needs more) the
// placement stops and the rest is extrapolated: removed = the target (make_pores overshoots it by
// less than one pore), split among fibre and matrix and among the face groups in the proportions
// of the pores placed so far; `exact` is then false.
struct PoreCensus {
  std::size_t removed = 0;            // particles removed
  std::size_t removed_in_fibers = 0;  // of them, inside a fibre (FiberLayout::contains)
  FaceBitCounts removed_by_faces{};   // of them, per face-bit combination (face_bits)
  std::size_t pores = 0;              // pores placed
  bool exact = true;
};
PoreCensus census_pores(const PorositySettings& settings, const Lattice& lattice, const FiberLayout* fibers,
                        std::size_t max_pores = 1'000'000);

}  // namespace scribesph::geometry
