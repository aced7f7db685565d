#pragma once
// Fibre layout of a fibre-reinforced block: which particles lie inside a fibre cylinder.
//
// The fibres are parallel cylinders of one diameter whose axes form a square or hexagonal array of
// one pitch in the plane across them. Cross-section coordinates (u, v) with the axis a:
//   u = x projected across a (y projected across a when a is along x), normalised;
//   v = a x u, its sign chosen so that v points up (+z), or along +y when v is horizontal.
// So transversal (a = y) has (u, v) = (x, z), normal (a = z) has (x, y), longitudinal (a = x) has
// (y, z), and a vector orientation equal to one of those axes gives the same layout.
//
// Default layout (the paper's Fig. 3, see docs/geometry.md): one fibre axis passes through the
// particle nearest to (Lx/2, 0, -pitch/2) — mid-length, on the grain's path centre line, half a
// pitch below the top surface. Fibres parallel to the surface then have a top row whose tops lie
// (pitch - diameter)/2 below z = 0 (1 um for 15 um fibres at 17 um pitch: one matrix layer above
// them at 1 um spacing), and the array is tiled from there. Putting an axis on a particle gives 15
// particles across a 15 um fibre at 1 um, as the paper's model had. `offset` (u, v) then shifts the
// whole array by that much, in m.
//
// Square array: axes at R + m p u + n p v. Hexagonal: rows along u at pitch p, rows sqrt(3)/2 p
// apart along v, every other row shifted by p/2 (every axis has six neighbours at distance p).
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "geometry/lattice.hpp"
#include "geometry/settings.hpp"

namespace scribesph::geometry {

struct FiberLayout {
  Vec3 axis;       // unit vector along the fibres
  Vec3 u, v;       // unit vectors across them; (u, v, axis) orthonormal
  Vec3 reference;  // a point on the axis of one fibre
  double radius = 0.0;
  double pitch = 0.0;
  FiberPacking packing = FiberPacking::square;

  // Distance from p to the nearest fibre axis.
  double distance_to_nearest_axis(const Vec3& p) const;
  // Inside a fibre: the particle centre strictly within a radius of an axis.
  bool contains(const Vec3& p) const { return distance_to_nearest_axis(p) < radius; }
};

// Throws InputError naming workpiece.fibers.<key> when the diameter or pitch is not positive and
// finite, the diameter is larger than the pitch (fibres would overlap), the offset is not finite, or
// a vector orientation is zero, not finite or not a unit vector (|a| within 1e-6 of 1).
void validate(const FiberSettings& settings);

// The unit axis of an orientation: transversal y, normal z, longitudinal x, vector settings.axis.
// For a named orientation the name decides, whatever settings.axis holds.
Vec3 fiber_axis(const FiberSettings& settings);

// Validates and builds the layout in the block of `lattice` (see the default layout above).
FiberLayout make_fiber_layout(const FiberSettings& settings, const Lattice& lattice);

// 1 for particles inside a fibre, 0 for matrix, in the order of `points`.
std::vector<std::uint8_t> fiber_mask(const FiberLayout& layout, const std::vector<Vec3>& points);

// The number of lattice particles inside a fibre: exactly the count of FiberLayout::contains over
// the lattice, without visiting every particle. The lattice is cut into rows along the axis x, y or
// z most nearly parallel to the fibres. A row parallel to them is all in or all out (one test); on
// any other row each fibre it passes holds the particles of one interval, the row's chord through
// that cylinder, counted in closed form. The particles at the chord's ends, the only ones whose
// verdict round-off can change, are tested with contains itself. The cost is about one operation
// per row and fibre crossed: seconds for 10^10 particles, against hours for a loop over them
// (the test compares the two on every orientation and packing).
std::size_t count_in_fibers(const FiberLayout& layout, const Lattice& lattice);

// The measured fibre ratio: the fraction of the block's particles that lie in a fibre (what
// `scribesph info` reports, the fibre particle count over all particles). On a cubic lattice every
// particle stands for the same volume, so this is the fibre volume fraction of the discretised block.
double fiber_ratio(const FiberLayout& layout, const Lattice& lattice);

// The ideal area fraction of the array: pi d^2 / (4 p^2) square, pi d^2 / (2 sqrt(3) p^2) hexagonal.
double nominal_fiber_ratio(const FiberSettings& settings);

}  // namespace scribesph::geometry
