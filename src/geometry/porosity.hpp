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
#include "setup/case.hpp"

namespace scribesph::geometry {

struct PorosityResult {
  std::vector<std::uint8_t> keep;  // 1 = particle stays, in lattice order
  std::size_t removed = 0;         // particles removed
  std::size_t pores = 0;           // pores placed
  double removed_fraction = 0.0;   // removed / all particles
};

// Throws InputError naming workpiece.porosity.<key>: volume_fraction outside [0, 0.9], a pore
// diameter not positive or below the particle spacing (a pore that can miss every particle), location
// interface without fibres, or a target that cannot be reached (no admissible place for a pore found
// in many attempts, e.g. pores too large for the matrix gaps).
// `fibers` may be null (no fibres).
PorosityResult make_pores(const setup::PorositySettings& settings, const Lattice& lattice,
                          const FiberLayout* fibers);

}  // namespace scribesph::geometry
