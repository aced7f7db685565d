#pragma once
// The run time and memory of a distributed run on many ranks, predicted (docs/mpi.md, Scaling
// model). No MPI here: `scribesph info --ranks` and the documentation's tables use it.
//
// The cut: the continuum limit of parallel::Partition::bisect on a uniform block. A cell holding P
// ranks is cut across its longest extent at the fraction floor(P/2)/P, down to one rank per cell.
// On a uniform lattice the particle counts are the volumes' (pores and fibres do not move the
// count-balanced cuts much).
//
// Per rank: owned = N V_cell / V_block; halo = the particles within the list radius r of the cell
// and inside the block, n (V((cell + ball r) ∩ block) - V_cell) with n the number density; the
// neighbours are the other cells closer than r.
//
// Per step, for the busiest rank: compute = owned / (threads x rate per thread); the two halo
// updates = 2 (neighbours x latency + halo x bytes per halo particle and update / bandwidth); the
// collectives = reductions_per_step x latency x ceil(log2 ranks). What the model leaves out (it is
// small in the measurements of docs/mpi.md): the halo's share of the list builds, migrations at
// rebuilds, the grain's gather of its contact records, load imbalance from erosion and chips.
#include <vector>

#include "core/vec3.hpp"

namespace scribesph::parallel {

// One cell of the continuum cut: an axis-aligned box.
struct CellBox {
  Vec3 lo, hi;
};

// The cells of `ranks` ranks over the block [lo, hi] (ranks >= 1), in the part order of
// Partition::bisect.
std::vector<CellBox> continuum_cut(const Vec3& lo, const Vec3& hi, int ranks);

// The volume of the points within distance `radius` of `cell` (outside it) and inside `block`;
// `cell` lies inside `block`.
double halo_volume(const CellBox& cell, const CellBox& block, double radius);

struct ScalingInputs {
  Vec3 block_lo, block_hi;             // m, the workpiece's block
  double particles = 0.0;              // in the model
  double steps = 0.0;                  // of the run
  double list_radius = 0.0;            // m, kernel support + skin: the halo's depth
  double rate_per_thread = 0.0;        // particle-steps/s of one thread (a timed sample)
  double halo_bytes_per_particle = 0;  // sent per halo particle and step (both updates)
  double model_bytes = 0.0;            // the whole model's memory (driver/model_memory)
  double bytes_per_particle = 0.0;     // of the running solver, per local particle
  // The network, assumed (docs/mpi.md): InfiniBand HDR-class figures for one message.
  double latency_s = 2e-6;
  double bandwidth_bytes_per_s = 10e9;
  double reductions_per_step = 6;  // dt, rebuild test, stop, checkpoint, blow-up (2)
};

struct ScalingEstimate {
  int ranks = 1, threads = 1;
  double owned_per_rank = 0.0;
  double max_halo = 0.0, mean_halo = 0.0;  // particles
  int max_neighbours = 0;                  // ranks a rank exchanges halos with
  double compute_s_per_step = 0.0;
  double halo_s_per_step = 0.0;
  double collectives_s_per_step = 0.0;
  double wall_s = 0.0;                    // for the whole run
  double efficiency = 1.0;                // the serial compute time over ranks x threads x wall
  double setup_bytes_per_rank = 0.0;      // every rank builds the whole model (docs/mpi.md, Limits)
  double running_bytes_per_rank = 0.0;    // its share and halo afterwards
};

ScalingEstimate estimate_scaling(const ScalingInputs& in, int ranks, int threads);

}  // namespace scribesph::parallel
