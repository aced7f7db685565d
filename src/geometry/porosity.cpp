#include "geometry/porosity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::geometry {

namespace {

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

// The particles the pores must remove: volume_fraction of the lattice, rounded up.
std::size_t pore_target(const PorositySettings& s, const Lattice& lattice) {
  return static_cast<std::size_t>(std::ceil(s.volume_fraction * static_cast<double>(lattice.size())));
}

void validate_porosity(const PorositySettings& s, const Lattice& lattice, const FiberLayout* fibers) {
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
}

// The cells a pore at `c` of radius r may cover: [i0, i1) x [j0, j1) x [k0, k1).
struct CellBox {
  std::size_t i0, i1, j0, j1, k0, k1;
  CellBox(const Lattice& lattice, const Vec3& c, double r) {
    const Vec3 first = lattice.position(0, 0, 0);
    cell_range(c.x, r, first.x, lattice.spacing, lattice.nx, i0, i1);
    cell_range(c.y, r, first.y, lattice.spacing, lattice.ny, j0, j1);
    cell_range(c.z, r, first.z, lattice.spacing, lattice.nz, k0, k1);
  }
  template <class Visit>
  void for_each(Visit&& visit) const {
    for (std::size_t k = k0; k < k1; ++k)
      for (std::size_t j = j0; j < j1; ++j)
        for (std::size_t i = i0; i < i1; ++i) visit(i, j, k);
  }
};

// The placement of the header: centres drawn one after another until the removed particles reach
// the target. remove(c) removes the particles of a pore at c and returns how many were new;
// more() says whether to go on (the census stops early). Returns the particles removed and pores placed.
template <class Remove, class More>
std::pair<std::size_t, std::size_t> place_pores(const PorositySettings& s, const Lattice& lattice,
                                                const FiberLayout* fibers, Remove&& remove, More&& more) {
  const std::size_t total = lattice.size();
  const std::size_t target = pore_target(s, lattice);
  const double r = 0.5 * s.pore_diameter;
  const Vec3 lo = lattice.lower_corner(), ext = lattice.extent();
  std::mt19937_64 rng(s.seed);
  // Enough attempts for any reachable target: 1000 tries per pore a sphere's worth of particles
  // would need, and at least a million.
  const double pore_particles =
      std::max(1.0, 4.0 / 3.0 * std::numbers::pi * r * r * r / std::pow(lattice.spacing, 3));
  const auto max_attempts =
      static_cast<std::size_t>(std::max(1e6, 1000.0 * static_cast<double>(target) / pore_particles));
  std::size_t attempts = 0, removed = 0, pores = 0;
  while (removed < target && more(pores)) {
    if (++attempts > max_attempts) {
      throw InputError(fmt::format(
          "workpiece.porosity.volume_fraction: could not reach {} with pores of {} m in the {}: only {:.4f} "
          "after {} attempts (there is too little room for pores this large: smaller pores, a lower fraction or "
          "another location)",
          s.volume_fraction, s.pore_diameter,
          s.location == PoreLocation::matrix
              ? "matrix"
              : (s.location == PoreLocation::interface ? "interface" : "block"),
          static_cast<double>(removed) / static_cast<double>(total), max_attempts));
    }
    const double ux = uniform01(rng), uy = uniform01(rng), uz = uniform01(rng);
    const Vec3 c{lo.x + ux * ext.x, lo.y + uy * ext.y, lo.z + uz * ext.z};
    if (!admissible(c, r, s.location, fibers)) continue;
    const std::size_t newly = remove(c);
    if (newly == 0) continue;
    removed += newly;
    ++pores;
  }
  return {removed, pores};
}

// The pores placed so far, found by cell (edge: the pore diameter) through a chained hash table.
class PoreIndex {
 public:
  explicit PoreIndex(double diameter) : cell_(diameter) {}

  void add(const Vec3& c) {
    if (2 * (centres_.size() + 1) > head_.size()) rehash(std::max<std::size_t>(1024, 4 * head_.size()));
    centres_.push_back(c);
    const std::size_t b = bucket(cell_of(c));
    next_.push_back(head_[b]);
    head_[b] = static_cast<std::uint32_t>(centres_.size());  // 0 ends a chain
  }
  // The earlier pores whose spheres (radius r = diameter / 2) may overlap one at c: centres
  // closer than the diameter, all within the 27 cells around c's.
  void near(const Vec3& c, std::vector<Vec3>& out) const {
    out.clear();
    if (head_.empty()) return;
    const std::array<std::int64_t, 3> home = cell_of(c);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::array<std::int64_t, 3> key{home[0] + dx, home[1] + dy, home[2] + dz};
          for (std::uint32_t e = head_[bucket(key)]; e != 0; e = next_[e - 1]) {
            const Vec3& other = centres_[e - 1];
            if (norm2(other - c) < cell_ * cell_ && cell_of(other) == key) out.push_back(other);
          }
        }
  }

 private:
  std::array<std::int64_t, 3> cell_of(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x / cell_)), static_cast<std::int64_t>(std::floor(p.y / cell_)),
            static_cast<std::int64_t>(std::floor(p.z / cell_))};
  }
  std::size_t bucket(const std::array<std::int64_t, 3>& key) const {
    const auto h = static_cast<std::uint64_t>(key[0]) * 0x9E3779B97F4A7C15ull ^
                   static_cast<std::uint64_t>(key[1]) * 0xC2B2AE3D27D4EB4Full ^
                   static_cast<std::uint64_t>(key[2]) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h >> 20) & (head_.size() - 1);
  }
  void rehash(std::size_t buckets) {
    head_.assign(buckets, 0);
    for (std::size_t e = 0; e < centres_.size(); ++e) {
      const std::size_t b = bucket(cell_of(centres_[e]));
      next_[e] = head_[b];
      head_[b] = static_cast<std::uint32_t>(e + 1);
    }
  }

  double cell_;
  std::vector<Vec3> centres_;
  std::vector<std::uint32_t> next_, head_;
};

}  // namespace

PorosityResult make_pores(const PorositySettings& s, const Lattice& lattice, const FiberLayout* fibers) {
  validate_porosity(s, lattice, fibers);
  PorosityResult result;
  result.keep.assign(lattice.size(), 1);
  const double r = 0.5 * s.pore_diameter;
  auto remove = [&](const Vec3& c) {
    std::size_t newly = 0;
    CellBox(lattice, c, r).for_each([&](std::size_t i, std::size_t j, std::size_t k) {
      const std::size_t n = lattice.index(i, j, k);
      if (result.keep[n] && norm2(lattice.position(i, j, k) - c) < r * r) {
        result.keep[n] = 0;
        ++newly;
      }
    });
    if (newly > 0) result.centres.push_back(c);
    return newly;
  };
  std::tie(result.removed, result.pores) = place_pores(s, lattice, fibers, remove, [](std::size_t) { return true; });
  result.removed_fraction = static_cast<double>(result.removed) / static_cast<double>(lattice.size());
  return result;
}

std::vector<std::uint8_t> outside_pores(const std::vector<Vec3>& centres, double diameter,
                                        const std::vector<Vec3>& points) {
  std::vector<std::uint8_t> keep(points.size(), 1);
  if (centres.empty()) return keep;
  PoreIndex index(diameter);
  for (const Vec3& c : centres) index.add(c);
  const double r2 = 0.25 * diameter * diameter;
  std::vector<Vec3> near;
  for (std::size_t n = 0; n < points.size(); ++n) {
    index.near(points[n], near);
    for (const Vec3& c : near)
      if (norm2(points[n] - c) < r2) {
        keep[n] = 0;
        break;
      }
  }
  return keep;
}

PoreCensus census_pores(const PorositySettings& s, const Lattice& lattice, const FiberLayout* fibers,
                        std::size_t max_pores) {
  validate_porosity(s, lattice, fibers);
  PoreCensus census;
  const double r = 0.5 * s.pore_diameter;
  PoreIndex placed(s.pore_diameter);
  std::vector<Vec3> near;
  auto remove = [&](const Vec3& c) {
    placed.near(c, near);
    std::size_t newly = 0;
    CellBox(lattice, c, r).for_each([&](std::size_t i, std::size_t j, std::size_t k) {
      const Vec3 x = lattice.position(i, j, k);
      if (!(norm2(x - c) < r * r)) return;
      for (const Vec3& other : near)
        if (norm2(x - other) < r * r) return;  // an earlier pore removed it
      ++newly;
      if (fibers && fibers->contains(x)) ++census.removed_in_fibers;
      ++census.removed_by_faces[face_bits(lattice, i, j, k)];
    });
    if (newly > 0) placed.add(c);
    return newly;
  };
  auto more = [&](std::size_t pores) { return pores < max_pores; };
  std::tie(census.removed, census.pores) = place_pores(s, lattice, fibers, remove, more);
  const std::size_t target = pore_target(s, lattice);
  if (census.removed < target) {  // stopped at max_pores: scale what the placed pores removed
    census.exact = false;
    const double scale = static_cast<double>(target) / static_cast<double>(census.removed);
    census.removed_in_fibers = static_cast<std::size_t>(std::llround(scale * static_cast<double>(census.removed_in_fibers)));
    for (std::uint64_t& n : census.removed_by_faces) n = static_cast<std::uint64_t>(std::llround(scale * static_cast<double>(n)));
    census.removed = target;
  }
  return census;
}

}  // namespace scribesph::geometry
