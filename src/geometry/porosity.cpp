#include "geometry/porosity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::geometry {

namespace {

using setup::PoreLocation;

// A double uniform in [0, 1) from the top 53 bits of one draw.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

bool admissible(const Vec3& centre, double pore_radius, PoreLocation location, const FiberLayout* fibers) {
  if (location == PoreLocation::anywhere || fibers == nullptr) return true;
  const double to_axis = fibers->distance_to_nearest_axis(centre);
  if (location == PoreLocation::matrix) return to_axis >= fibers->radius + pore_radius;
  return std::abs(to_axis - fibers->radius) <= pore_radius;  // interface
}

// Index range [lo, hi) of the cells whose particle coordinate lies within r of c along one axis.
void cell_range(double c, double r, double first, double spacing, std::size_t n, std::size_t& lo,
                std::size_t& hi) {
  const double a = std::ceil((c - r - first) / spacing);
  const double b = std::floor((c + r - first) / spacing) + 1.0;
  lo = static_cast<std::size_t>(std::clamp(a, 0.0, static_cast<double>(n)));
  hi = static_cast<std::size_t>(std::clamp(b, 0.0, static_cast<double>(n)));
}

}  // namespace

PorosityResult make_pores(const setup::PorositySettings& s, const Lattice& lattice,
                          const FiberLayout* fibers) {
  if (!std::isfinite(s.volume_fraction) || s.volume_fraction < 0.0 || s.volume_fraction > 0.9) {
    throw InputError(
        fmt::format("workpiece.porosity.volume_fraction: must be in [0, 0.9], got {}", s.volume_fraction));
  }
  if (!std::isfinite(s.pore_diameter) || s.pore_diameter <= 0.0) {
    throw InputError(
        fmt::format("workpiece.porosity.pore_diameter: must be positive, got {} m", s.pore_diameter));
  }
  if (s.pore_diameter < lattice.spacing) {
    throw InputError(fmt::format(
        "workpiece.porosity.pore_diameter: {} m is below the particle spacing {} m and cannot be resolved",
        s.pore_diameter, lattice.spacing));
  }
  if (s.location == PoreLocation::interface && fibers == nullptr) {
    throw InputError("workpiece.porosity.location: 'interface' needs fibres ([workpiece.fibers])");
  }

  PorosityResult result;
  const std::size_t total = lattice.size();
  result.keep.assign(total, 1);
  const auto target = static_cast<std::size_t>(std::ceil(s.volume_fraction * static_cast<double>(total)));
  const double r = 0.5 * s.pore_diameter;
  const Vec3 lo = lattice.lower_corner(), ext = lattice.extent(), first = lattice.position(0, 0, 0);

  std::mt19937_64 rng(s.seed);
  // Enough attempts for any reachable target: 1000 tries per pore a sphere's worth of particles
  // would need, and at least a million.
  const double pore_particles =
      std::max(1.0, 4.0 / 3.0 * std::numbers::pi * r * r * r / std::pow(lattice.spacing, 3));
  const auto max_attempts =
      static_cast<std::size_t>(std::max(1e6, 1000.0 * static_cast<double>(target) / pore_particles));
  std::size_t attempts = 0;
  while (result.removed < target) {
    if (++attempts > max_attempts) {
      throw InputError(fmt::format(
          "workpiece.porosity: could not reach volume_fraction {} with pores of {} m in the {}: only {:.4f} "
          "after {} attempts",
          s.volume_fraction, s.pore_diameter,
          s.location == PoreLocation::matrix
              ? "matrix"
              : (s.location == PoreLocation::interface ? "interface" : "block"),
          result.removed_fraction, max_attempts));
    }
    const double ux = uniform01(rng), uy = uniform01(rng), uz = uniform01(rng);
    const Vec3 c{lo.x + ux * ext.x, lo.y + uy * ext.y, lo.z + uz * ext.z};
    if (!admissible(c, r, s.location, fibers)) continue;
    std::size_t i0, i1, j0, j1, k0, k1;
    cell_range(c.x, r, first.x, lattice.spacing, lattice.nx, i0, i1);
    cell_range(c.y, r, first.y, lattice.spacing, lattice.ny, j0, j1);
    cell_range(c.z, r, first.z, lattice.spacing, lattice.nz, k0, k1);
    std::size_t newly = 0;
    for (std::size_t k = k0; k < k1; ++k)
      for (std::size_t j = j0; j < j1; ++j)
        for (std::size_t i = i0; i < i1; ++i) {
          const std::size_t n = lattice.index(i, j, k);
          if (result.keep[n] && norm2(lattice.position(i, j, k) - c) < r * r) {
            result.keep[n] = 0;
            ++newly;
          }
        }
    if (newly == 0) continue;
    result.removed += newly;
    ++result.pores;
    result.removed_fraction = static_cast<double>(result.removed) / static_cast<double>(total);
  }
  return result;
}

}  // namespace scribesph::geometry
