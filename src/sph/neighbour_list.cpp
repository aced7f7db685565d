#include "sph/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace scribesph::sph {

namespace {

constexpr int key_bits = 21;  // per axis: 2^21 cells of list_radius, metres at micrometre spacing
constexpr std::int64_t key_cells = std::int64_t{1} << key_bits;
constexpr std::uint64_t axis_mask = static_cast<std::uint64_t>(key_cells - 1);

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << key_bits) |
         (static_cast<std::uint64_t>(z) << (2 * key_bits));
}

// The bounding box of the active particles ([lo, hi], empty with lo.x > hi.x) and their number.
std::size_t active_bounds(std::span<const Vec3> positions, std::span<const std::uint8_t> active, Vec3& lo, Vec3& hi) {
  lo = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  hi = -lo;
  std::size_t active_count = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!active[i]) continue;
    ++active_count;
    const Vec3& p = positions[i];
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return active_count;
}

}  // namespace

// Cells of edge list_radius, numbered from the box's low corner, found through a hash table of
// buckets: memory and time scale with the number of active particles, not with the box, so a few
// fragments flying far from the block cost nothing. Each particle keeps its cell's key, and a
// bucket's particles are matched against the cell looked for, so cells that share a bucket are
// told apart and no neighbour is found twice.
struct NeighbourList::CellHash {
  Vec3 lo;
  double cell = 0.0;
  int bucket_bits = 6;

  CellHash(const Vec3& low, const Vec3& high, double edge, std::size_t active_count) : lo(low), cell(edge) {
    for (const double extent : {high.x - low.x, high.y - low.y, high.z - low.z}) {
      if (!(extent / cell < static_cast<double>(key_cells - 2))) {
        throw RunError("neighbour search: the particles spread over too many cells (blow-up?)");
      }
    }
    while ((std::size_t{1} << bucket_bits) < active_count / 2) ++bucket_bits;
  }
  std::size_t buckets() const { return std::size_t{1} << bucket_bits; }
  std::size_t bucket_of(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bucket_bits));
  }
  std::uint64_t key_of(const Vec3& p) const {
    return pack(static_cast<std::int64_t>((p.x - lo.x) / cell), static_cast<std::int64_t>((p.y - lo.y) / cell),
                static_cast<std::int64_t>((p.z - lo.z) / cell));
  }
};

void NeighbourList::build(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
                          double list_radius, std::span<const std::uint32_t> order, std::size_t listed,
                          std::span<const double> radii) {
  radius_ = list_radius;
  ++builds_;
  Vec3 lo, hi;
  const std::size_t active_count = active_bounds(positions, active, lo, hi);
  offsets_.assign(positions.size() + 1, 0);
  built_positions_.assign(positions.begin(), positions.end());
  if (lo.x > hi.x) {  // nothing active
    indices_.clear();
    return;
  }
  if (!radii.empty()) {
    fill_graded_lists(lo, hi, positions, active, radii, order, listed);
    return;
  }
  const CellHash hash(lo, hi, list_radius, active_count);
  sort_into_buckets(hash, positions, active);
  fill_lists(hash, positions, active, order, listed);
}

namespace {
// Counting sort of the particles for which member(i) holds into the buckets of `hash`, in index
// order within each bucket: their keys (keys[i]), the buckets' first entries (start, buckets + 1)
// and the particles bucket by bucket; `fill` is scratch. (Hash: NeighbourList::CellHash.)
template <class Hash, class Member>
void bucket_sort(const Hash& hash, std::span<const Vec3> positions, const Member& member,
                 std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& start,
                 std::vector<std::uint32_t>& particles, std::vector<std::uint32_t>& fill) {
  const std::size_t n = positions.size();
  const std::size_t buckets = hash.buckets();
  keys.resize(n);
  start.assign(buckets + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!member(i)) continue;
    const std::uint64_t key = hash.key_of(positions[i]);
    keys[i] = key;
    ++start[hash.bucket_of(key) + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  particles.resize(start.back());
  fill.assign(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!member(i)) continue;
    particles[fill[hash.bucket_of(keys[i])]++] = static_cast<std::uint32_t>(i);
  }
}
}  // namespace

void NeighbourList::sort_into_buckets(const CellHash& hash, std::span<const Vec3> positions,
                                      std::span<const std::uint8_t> active) {
  bucket_sort(hash, positions, [&](std::size_t i) { return active[i] != 0; }, particle_key_, cell_start_,
              cell_particles_, counts_);
}

void NeighbourList::fill_lists(const CellHash& cells, std::span<const Vec3> positions,
                               std::span<const std::uint8_t> active, std::span<const std::uint32_t> order,
                               std::size_t listed) {
  const std::size_t n = positions.size();
  const CellHash hash = cells;  // a local copy: the stores into the lists cannot alias it
  const double r2 = radius_ * radius_;
  // Visits the neighbours of i (in bucket order: the lists are sorted afterwards); `emit(j)` is
  // called for each.
  auto for_each_neighbour = [&](std::size_t i, auto&& emit) {
    const std::uint64_t key = particle_key_[i];
    const auto cx = static_cast<std::int64_t>(key & axis_mask);
    const auto cy = static_cast<std::int64_t>((key >> key_bits) & axis_mask);
    const auto cz = static_cast<std::int64_t>(key >> (2 * key_bits));
    const Vec3 pi = positions[i];
    for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= cz + 1; ++z)
      for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= cy + 1; ++y)
        for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= cx + 1; ++x) {
          const std::uint64_t wanted = pack(x, y, z);
          const std::size_t b = hash.bucket_of(wanted);
          for (std::uint32_t k = cell_start_[b]; k < cell_start_[b + 1]; ++k) {
            const std::uint32_t j = cell_particles_[k];
            if (j == i || particle_key_[j] != wanted) continue;
            const Vec3 d = positions[j] - pi;
            if (norm2(d) < r2) emit(j);
          }
        }
  };

  count_fill_and_sort(n, active, order, listed, for_each_neighbour);
}

template <class Visit>
void NeighbourList::count_fill_and_sort(std::size_t n, std::span<const std::uint8_t> active,
                                        std::span<const std::uint32_t> order, std::size_t listed,
                                        const Visit& for_each_neighbour) {
  const auto gets_list = [&](std::size_t i) { return active[i] && i < listed; };
  // Pass 1: counts; pass 2: fill. Both are per-particle gathers, safe in parallel.
  std::vector<std::uint32_t>& counts = counts_;
  counts.assign(n, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!gets_list(i)) continue;
    std::uint32_t k = 0;
    for_each_neighbour(i, [&](std::uint32_t) { ++k; });
    counts[i] = k;
  }
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + counts[i];
  // Every entry is written below: resizing without clearing first zero-fills only what grows (a
  // clear() here cost a serial memset of the whole list, 30 MB at 10^5 particles, every build).
  indices_.resize(offsets_[n]);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!gets_list(i)) continue;
    std::uint64_t k = offsets_[i];
    for_each_neighbour(i, [&](std::uint32_t j) { indices_[k++] = j; });
    const auto first = indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[i]);
    const auto last = indices_.begin() + static_cast<std::ptrdiff_t>(k);
    if (order.empty()) {
      std::sort(first, last);
    } else {
      std::sort(first, last, [&](std::uint32_t a, std::uint32_t b) { return order[a] < order[b]; });
    }
  }
}

// A grid per radius R_c over the particles of that radius, cells of edge R_c (all from the same
// low corner). Particle i looks into grid c as far as (R_i + R_c)/2: one cell around it when R_c is
// the larger, more when the grid is finer than i's own radius (a coarse particle among fine ones).
void NeighbourList::fill_graded_lists(const Vec3& lo, const Vec3& hi, std::span<const Vec3> positions,
                                      std::span<const std::uint8_t> active, std::span<const double> radii,
                                      std::span<const std::uint32_t> order, std::size_t listed) {
  const std::size_t n = positions.size();
  std::vector<double> classes;
  for (std::size_t i = 0; i < n; ++i)
    if (active[i]) classes.push_back(radii[i]);
  std::sort(classes.begin(), classes.end());
  classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
  std::vector<std::uint32_t> class_of(n, 0);
  std::vector<std::size_t> members(classes.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    class_of[i] = static_cast<std::uint32_t>(std::lower_bound(classes.begin(), classes.end(), radii[i]) - classes.begin());
    ++members[class_of[i]];
  }
  struct Grid {
    CellHash hash;
    std::vector<std::uint32_t> start, particles;
  };
  std::vector<Grid> grids;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    grids.push_back({CellHash(lo, hi, classes[c], members[c]), {}, {}});
    // Each particle's key is written by its own class's pass only.
    bucket_sort(grids.back().hash, positions, [&](std::size_t i) { return active[i] && class_of[i] == c; },
                particle_key_, grids.back().start, grids.back().particles, counts_);
  }
  auto for_each_neighbour = [&](std::size_t i, auto&& emit) {
    const Vec3 pi = positions[i];
    for (std::size_t c = 0; c < grids.size(); ++c) {
      const Grid& g = grids[c];
      const double reach = 0.5 * (radii[i] + classes[c]);
      const double reach2 = reach * reach;
      const auto k = static_cast<std::int64_t>(std::ceil(reach / g.hash.cell));
      const std::uint64_t own = g.hash.key_of(pi);
      const auto cx = static_cast<std::int64_t>(own & axis_mask);
      const auto cy = static_cast<std::int64_t>((own >> key_bits) & axis_mask);
      const auto cz = static_cast<std::int64_t>(own >> (2 * key_bits));
      const auto last = [&](std::int64_t centre) { return std::min(centre + k, key_cells - 1); };
      for (std::int64_t z = std::max<std::int64_t>(cz - k, 0); z <= last(cz); ++z)
        for (std::int64_t y = std::max<std::int64_t>(cy - k, 0); y <= last(cy); ++y)
          for (std::int64_t x = std::max<std::int64_t>(cx - k, 0); x <= last(cx); ++x) {
            const std::uint64_t wanted = pack(x, y, z);
            const std::size_t b = g.hash.bucket_of(wanted);
            for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e) {
              const std::uint32_t j = g.particles[e];
              if (j == i || particle_key_[j] != wanted) continue;
              if (norm2(positions[j] - pi) < reach2) emit(j);
            }
          }
    }
  };
  count_fill_and_sort(n, active, order, listed, for_each_neighbour);
}

bool NeighbourList::needs_rebuild(std::span<const Vec3> positions, std::span<const std::uint8_t> flags,
                                  std::uint8_t ignored, double skin) const {
  if (positions.size() != built_positions_.size() || flags.size() != positions.size()) return true;
  const double limit2 = 0.25 * skin * skin;
  const std::size_t n = positions.size();
  int moved = 0;
#pragma omp parallel for reduction(| : moved) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!(flags[i] & ignored) && norm2(positions[i] - built_positions_[i]) > limit2) moved |= 1;
  }
  return moved != 0;
}

std::size_t NeighbourList::memory_bytes() const {
  return offsets_.capacity() * sizeof(std::uint64_t) + indices_.capacity() * sizeof(std::uint32_t) +
         built_positions_.capacity() * sizeof(Vec3) +
         (cell_start_.capacity() + cell_particles_.capacity() + counts_.capacity()) * sizeof(std::uint32_t) +
         particle_key_.capacity() * sizeof(std::uint64_t);
}

std::size_t NeighbourList::planned_memory_bytes(std::size_t particles, std::size_t pairs) {
  // offsets_, built_positions_, particle_key_, cell_particles_, counts_ per particle; cell_start_
  // has fewer buckets than particles (CellHash: the power of two at or above half of them, plus one).
  const std::size_t per_particle = sizeof(std::uint64_t) + sizeof(Vec3) + sizeof(std::uint64_t) + 3 * sizeof(std::uint32_t);
  return (particles + 1) * per_particle + pairs * sizeof(std::uint32_t);
}

}  // namespace scribesph::sph
