#pragma once
// The displacement of a particle off its lattice site ([workpiece.jitter], geometry/settings.hpp):
// each coordinate by amplitude · spacing · u, u uniform in [-1, 1), from a counter-based hash of the
// seed, the particle's place in the block (its index among the block's lattice sites before pores
// are cut) and the coordinate. A hash, not a random stream, so the displacement of a particle is the
// same whatever the order in which particles are built, and on any number of threads or ranks.
#include <cstdint>

#include "core/vec3.hpp"
#include "geometry/settings.hpp"

namespace scribesph::geometry {

// A 64-bit finaliser (the splitmix64 output function, Steele, Lea and Flood, OOPSLA 2014): every
// input bit changes about half of the output bits.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// u in [-1, 1) for (seed, place, coordinate): the top 53 bits of the hash as a fraction.
constexpr double jitter_unit(std::uint64_t seed, std::uint64_t place, unsigned coordinate) {
  const std::uint64_t h = mix64(mix64(seed ^ 0x9e3779b97f4a7c15ULL) + 3 * place + coordinate);
  return 2.0 * static_cast<double>(h >> 11) * 0x1.0p-53 - 1.0;
}

inline Vec3 jitter_displacement(const JitterSettings& j, std::uint64_t place, double spacing) {
  const double a = j.amplitude * spacing;
  return {a * jitter_unit(j.seed, place, 0), a * jitter_unit(j.seed, place, 1), a * jitter_unit(j.seed, place, 2)};
}

}  // namespace scribesph::geometry
