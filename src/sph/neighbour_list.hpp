#pragma once
// Verlet neighbour lists built with a cell-linked list (cells found through a hash table, so the
// cost follows the particles, not the size of the box they are spread over).
//
// Each particle's list holds every other particle within the list radius r_list = r_support + skin,
// sorted by index, so that sums over neighbours are reproducible for any thread count, and do not
// depend on when the list was built either (a restart that rebuilds the lists sums in the same order
// as the run it continues). The list stays valid while no particle has moved
// more than skin/2 since the build: two particles then cannot have closed a gap larger than skin.
#include <cstdint>
#include <cstddef>
#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace scribesph::sph {

class NeighbourList {
 public:
  // Builds the lists of all particles whose `active` entry is nonzero (inactive particles have empty
  // lists and appear in no list). A domain decomposition (sph/domain.hpp) passes `order`, the
  // particles' ids: each list is then sorted by id instead of by index (the serial order, whichever
  // process holds the particles), and only the first `listed` particles (the owned ones) get lists;
  // the others appear in lists only.
  //
  // A graded block (docs/grading.md) passes `radii`, a list radius per particle (its own support +
  // skin): j is then in i's list when |x_i − x_j| < (R_i + R_j)/2, which is symmetric, and
  // `list_radius` is the smallest of them. The particles are sorted into one cell grid per radius,
  // with cells of that radius, so that the fine particles' search stays as short as on a uniform
  // block: a particle looks into each grid as far as its pairs with that grid's particles reach.
  void build(std::span<const Vec3> positions, std::span<const std::uint8_t> active, double list_radius,
             std::span<const std::uint32_t> order = {}, std::size_t listed = SIZE_MAX,
             std::span<const double> radii = {});

  // True when some particle has moved more than half the skin since the last build, leaving out the
  // particles whose `flags` have a bit of `ignored` set: those that take part in no sum any more
  // (eroded debris, which may fly off fast) must not force rebuilds nobody needs.
  bool needs_rebuild(std::span<const Vec3> positions, std::span<const std::uint8_t> flags, std::uint8_t ignored,
                     double skin) const;

  std::span<const std::uint32_t> of(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  // Position of i's first entry in the concatenated lists (for per-entry data kept alongside them).
  std::uint64_t offset(std::size_t i) const { return offsets_[i]; }
  std::size_t total_pairs() const { return indices_.size(); }
  std::size_t builds() const { return builds_; }
  double list_radius() const { return radius_; }
  std::size_t memory_bytes() const;
  // What memory_bytes() comes to for `particles` particles (all active) and `pairs` entries.
  static std::size_t planned_memory_bytes(std::size_t particles, std::size_t pairs);

  // For checkpoints: the positions of the last build. A restart rebuilds from these (and the same
  // active mask) with restore(), which gives the same lists in the same order and, compared with the
  // same reference, the same later rebuild decisions as the run that wrote the checkpoint.
  std::span<const Vec3> built_positions() const { return built_positions_; }
  // `order` and `listed` as for build() (a process's share of a distributed run).
  void restore(std::span<const Vec3> built_positions, std::span<const std::uint8_t> active,
               double list_radius, std::size_t builds, std::span<const std::uint32_t> order = {},
               std::size_t listed = SIZE_MAX, std::span<const double> radii = {}) {
    build(built_positions, active, list_radius, order, listed, radii);
    builds_ = builds;
  }

 private:
  struct CellHash;  // the cells of a build and the hash table of buckets they are found through
  // The active particles' cell keys, sorted into the hash table's buckets (cell_start_, cell_particles_).
  void sort_into_buckets(const CellHash& hash, std::span<const Vec3> positions, std::span<const std::uint8_t> active);
  // offsets_ and indices_ from the buckets.
  void fill_lists(const CellHash& hash, std::span<const Vec3> positions, std::span<const std::uint8_t> active,
                  std::span<const std::uint32_t> order, std::size_t listed);
  // The same with a radius per particle (one grid per radius).
  void fill_graded_lists(const Vec3& lo, const Vec3& hi, std::span<const Vec3> positions,
                         std::span<const std::uint8_t> active, std::span<const double> radii,
                         std::span<const std::uint32_t> order, std::size_t listed);
  // Counts per particle into offsets_, then every list filled by `for_each_neighbour(i, emit)` and
  // sorted (by index, or by `order`).
  template <class Visit>
  void count_fill_and_sort(std::size_t n, std::span<const std::uint8_t> active, std::span<const std::uint32_t> order,
                           std::size_t listed, const Visit& for_each_neighbour);

  std::vector<std::uint64_t> offsets_;  // size n + 1
  std::vector<std::uint32_t> indices_;
  std::vector<Vec3> built_positions_;
  // Cell-list scratch (a hash table of buckets of cells), kept between builds so that rebuilding
  // does not allocate.
  std::vector<std::uint32_t> cell_start_, cell_particles_;
  std::vector<std::uint64_t> particle_key_;
  std::vector<std::uint32_t> counts_;
  double radius_ = 0.0;
  std::size_t builds_ = 0;
};

}  // namespace scribesph::sph
