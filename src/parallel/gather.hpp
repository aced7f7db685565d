#pragma once
// What rank 0 needs of the other processes' particles to write the outputs of a distributed run as
// a serial run writes them (docs/mpi.md): particles by id for frames and probes, and the
// per-particle terms of energy.csv's sums, added on rank 0 in id order.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include "parallel/comm.hpp"
#include "sph/particles.hpp"
#include "sph/solver.hpp"

namespace scribesph::parallel {

// The owned particles (the first `owned` of `local`) whose ids are in `ids` (ascending; empty: all)
// into `mirror` on rank 0, at index = id, every field; `mirror` must hold every id there.
void gather_particles(const Comm& comm, const sph::Particles& local, std::size_t owned,
                      std::span<const std::uint32_t> ids, sph::Particles& mirror);

// sph::energy_momentum over every process's owned particles, summed in id order as the serial run
// sums them (`total` particles in all); the result is meaningful on rank 0 only.
sph::EnergyMomentum gather_energy_momentum(const Comm& comm, const sph::Particles& local, std::size_t owned,
                                           std::size_t total);

// The owned entries of a per-particle array (`field[i]` for local i < `owned`, of particle `ids[i]`)
// on rank 0 at index = id, `total` entries; empty elsewhere. For the per-particle state a checkpoint
// holds beyond sph::Particles (the neighbour-list reference, the grain's tractions).
template <class T>
std::vector<T> gather_by_id(const Comm& comm, std::span<const std::uint32_t> ids, std::span<const T> field,
                            std::size_t owned, std::size_t total) {
  static_assert(std::is_trivially_copyable_v<T>, "entries travel as bytes");
  constexpr std::size_t width = sizeof(std::uint32_t) + sizeof(T);
  Bytes mine(owned * width);
  for (std::size_t i = 0; i < owned; ++i) {
    std::memcpy(mine.data() + i * width, &ids[i], sizeof(std::uint32_t));
    std::memcpy(mine.data() + i * width + sizeof(std::uint32_t), &field[i], sizeof(T));
  }
  std::vector<Bytes> all;
  comm.gather_to_root(mine, all);
  std::vector<T> by_id;
  if (!comm.root()) return by_id;
  by_id.resize(total);
  for (const Bytes& part : all) {
    for (std::size_t at = 0; at + width <= part.size(); at += width) {
      std::uint32_t id = 0;
      std::memcpy(&id, part.data() + at, sizeof id);
      std::memcpy(&by_id[id], part.data() + at + sizeof id, sizeof(T));
    }
  }
  return by_id;
}

// Every process's `value` added on rank 0 in rank order (the sum depends on the partition in its
// last bits: for the supports' reaction impulse, which no output shows).
Vec3 sum_on_root(const Comm& comm, const Vec3& value);

}  // namespace scribesph::parallel
