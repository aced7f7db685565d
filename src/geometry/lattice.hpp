#pragma once
// The workpiece block as a cubic lattice of particles, and the face groups that boundary conditions
// name ("bottom", "front_lower_half", ...).
//
// Block coordinates (SPEC, case-file schema): x in [0, Lx] is the scribing direction, y in
// [-Ly/2, Ly/2], z in [-Lz, 0] with the original top surface at z = 0. Particles sit at cell
// centres:
//   x = (i + 0.5) s,   y = -ny s / 2 + (j + 0.5) s,   z = -nz s + (k + 0.5) s,
// with n = floor(L / s) along each axis (a relative tolerance of 1e-6 absorbs round-off, so that
// 119 um / 1 um is 119). When L is a whole number of spacings this is the block exactly; otherwise
// the lattice is the block shrunk to whole cells, keeping the front face x = 0, the centre line
// y = 0 and the top surface z = 0 where they are (those three are what the grain is placed
// against).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec3.hpp"

namespace scribesph::geometry {

struct Lattice {
  double spacing = 0.0;
  std::size_t nx = 0, ny = 0, nz = 0;

  std::size_t size() const { return nx * ny * nz; }
  // Particle order: x fastest, then y, then z (bottom layer first).
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return i + nx * (j + ny * k); }
  Vec3 position(std::size_t i, std::size_t j, std::size_t k) const {
    return {(static_cast<double>(i) + 0.5) * spacing,
            (static_cast<double>(j) + 0.5 - 0.5 * static_cast<double>(ny)) * spacing,
            (static_cast<double>(k) + 0.5 - static_cast<double>(nz)) * spacing};
  }
  // The block the lattice fills: whole cells around the particles.
  Vec3 lower_corner() const {
    return {0.0, -0.5 * static_cast<double>(ny) * spacing, -static_cast<double>(nz) * spacing};
  }
  Vec3 upper_corner() const {
    return {static_cast<double>(nx) * spacing, 0.5 * static_cast<double>(ny) * spacing, 0.0};
  }
  Vec3 extent() const { return upper_corner() - lower_corner(); }
};

// The lattice of a block `size` (along x, y, z) at `spacing`. Throws InputError naming
// workpiece.spacing or workpiece.size when a value is not positive and finite or the block is
// thinner than one spacing.
Lattice make_lattice(const Vec3& size, double spacing);

// All particle positions in lattice order.
std::vector<Vec3> positions(const Lattice& lattice);

// Face groups as bits. A particle is on a face when it is in the outermost particle layer on that
// side; front_lower_half is the front layer strictly below z = -Lz/2 (Lz of the lattice).
enum FaceBit : std::uint8_t {
  face_top = 1u << 0,
  face_bottom = 1u << 1,
  face_front = 1u << 2,  // x = 0, the face the grain enters through
  face_back = 1u << 3,   // x = Lx
  face_left = 1u << 4,   // y = -Ly/2
  face_right = 1u << 5,  // y = +Ly/2
  face_front_lower_half = 1u << 6,
};

std::uint8_t face_bits(const Lattice& lattice, std::size_t i, std::size_t j, std::size_t k);
// The face bits of every particle, in lattice order.
std::vector<std::uint8_t> face_groups(const Lattice& lattice);

// The number of particles with each combination of face bits (index: the bits, 0..127), from the
// lattice's size alone: a particle's bits depend only on whether each of its indices is the first,
// the last or one in between (and k on which side of the middle it is), so a few dozen classes
// cover the lattice. The same counts as face_bits over every particle, for any size.
using FaceBitCounts = std::array<std::uint64_t, 128>;
FaceBitCounts face_bit_counts(const Lattice& lattice);

// The particles whose centre lies in the box [lo, hi] (bounds included), counted per axis.
std::size_t count_in_box(const Lattice& lattice, const Vec3& lo, const Vec3& hi);

// "top" -> face_top, ...; throws InputError naming `key` for an unknown name.
std::uint8_t face_bit_from_name(std::string_view name, std::string_view key);
// The union of the named faces (e.g. workpiece.fixed).
std::uint8_t face_mask_from_names(const std::vector<std::string>& names, std::string_view key);
std::string_view face_name(FaceBit bit);

}  // namespace scribesph::geometry
