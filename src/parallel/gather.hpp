#pragma once
// What rank 0 needs of the other processes' particles to write the outputs of a distributed run as
// a serial run writes them (docs/mpi.md): particles by id for frames and probes, and the
// per-particle terms of energy.csv's sums, added on rank 0 in id order.
#include <cstddef>
#include <cstdint>
#include <span>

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

}  // namespace scribesph::parallel
