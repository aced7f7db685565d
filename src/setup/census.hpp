#pragma once
// The workpiece of a case counted, not built: what `scribesph info` reports and the memory check of
// `scribesph run` needs, for any size, in memory that does not grow with the particles.
//
// Every count equals what build_workpiece gives (tests/setup/test_census.cpp compares them):
//   - the lattice from its size; face groups and fixed particles from geometry::face_bit_counts;
//   - fibre particles from geometry::count_in_fibers (rows of the lattice, not particles);
//   - pores from geometry::census_pores (the same draws, the pores kept in a hash, not a flag per
//     particle): exact up to a million pores, extrapolated beyond (`exact` false);
//   - the velocity regions' particles from geometry::count_in_box, with build_workpiece's error for
//     an empty one (counted before the pores: a region that only pores empty is not caught here).
// The build's other errors (materials, fibres, pores, faces) are the same, in the same order.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "geometry/lattice.hpp"
#include "setup/build.hpp"
#include "setup/case.hpp"

namespace scribesph::setup {

struct WorkpieceCensus {
  geometry::Lattice lattice;
  std::vector<std::string> material_names;         // the [materials] keys, Workpiece's order
  std::vector<std::size_t> particles_per_material;  // same order
  std::size_t particles = 0;
  std::optional<double> fiber_ratio;  // fibre particles / lattice particles, before the pores
  std::size_t pores_removed = 0;
  bool exact = true;                    // false: the pore counts are extrapolated (see above)
  geometry::FaceBitCounts by_faces{};   // particles per face-bit combination
  std::size_t fixed_particles = 0;
  // The largest c + |v| of a particle at t = 0, for the first time step: the largest reference sound
  // speed of a material with particles plus the largest initial speed (workpiece.initial_velocity
  // or a velocity region's), a bound that is the build's value unless the fastest material and the
  // fastest region do not meet.
  double max_signal_speed = 0.0;
  double min_particle_mass = 0.0;  // kg, the lightest material's density times spacing^3

  // Particles on the face `bit` (one bit of geometry::FaceBit).
  std::size_t on_face(std::uint8_t bit) const;
};

// Throws InputError as build_workpiece does (naming the case file and key).
WorkpieceCensus census_workpiece(const Case& c);

// A workpiece with the case's lattice and materials, the census's counts, and as particles only the
// eight corners of the lattice, at rest, with the lightest material: everything setup::build_grain
// and GrainContact::leaving_time and stable_dt read (the block's bounds, the moduli of the materials
// present, the lightest mass). For describing the grain of a case too large to build.
Workpiece stand_in_workpiece(const Case& c, const WorkpieceCensus& census);

}  // namespace scribesph::setup
