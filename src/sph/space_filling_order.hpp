#pragma once
// Reordering particles along a Morton (Z-order) curve of their positions, for memory locality of the
// neighbour gathers: particles close in space get close indices. Meant for the model set-up, before
// the solver, probes and outputs take particle indices; Particles::id keeps each particle's set-up
// identity. See docs/performance.md for what it was measured to gain.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "sph/particles.hpp"

namespace scribesph::sph {

namespace detail {
// Spreads the low 21 bits of v so that two zero bits separate each (the Morton interleave).
inline std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

template <class T>
void permute(std::vector<T>& field, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = field[order[k]];
  field.swap(out);
}
}  // namespace detail

// The order of the particles along the Morton curve of cells of edge `cell` (ties by index, so the
// order is deterministic).
inline std::vector<std::uint32_t> morton_order(const Particles& p, double cell) {
  const std::size_t n = p.size();
  Vec3 lo = n ? p.position[0] : Vec3{};
  for (const Vec3& x : p.position) lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    // + ½: a lattice at spacing `cell` lands in the middle of its cells, away from rounding at the edges.
    const Vec3 c = (p.position[i] - lo) / cell + Vec3{0.5, 0.5, 0.5};
    key[i] = detail::spread_bits(static_cast<std::uint64_t>(c.x)) |
             detail::spread_bits(static_cast<std::uint64_t>(c.y)) << 1 |
             detail::spread_bits(static_cast<std::uint64_t>(c.z)) << 2;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

// Applies `order` (new index k holds old particle order[k]) to every field.
inline void reorder(Particles& p, const std::vector<std::uint32_t>& order) {
  p.for_each_field([&](auto& field) { detail::permute(field, order); });
}

}  // namespace scribesph::sph
