#pragma once
// A run spread over MPI processes (`mpirun -np N scribesph run`, docs/mpi.md): the same case, the
// same outputs, byte for byte, as the serial run. Every process builds the model, the recursive
// bisection gives each its cell, and each advances its own particles with halo copies of its
// neighbours'; rank 0 gathers what the tables and frames need and writes them with the serial
// writers. Phase 1: no checkpoints and no restart (refused, exit 2), no stop on SIGINT (the
// processes end without a checkpoint).
#include "driver/run_case.hpp"

namespace scribesph::driver {

// run_case's counterpart when parallel::distributed(); the summary is rank 0's (empty elsewhere).
RunSummary run_distributed(const setup::Case& c, const RunOptions& options, RestartPoint* restart);

}  // namespace scribesph::driver
