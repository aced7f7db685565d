#pragma once
// A pass continued on the end state of another run (`scribesph run CASE --continue-from RUN_DIR`,
// docs/grinding.md): the workpiece as the first pass left it, a new grain, run and outputs.
#include <filesystem>

#include "io/checkpoint.hpp"
#include "setup/case.hpp"

namespace scribesph::driver {

struct Continuation {
  std::filesystem::path from;  // the run folder continued
  io::Checkpoint state;        // its final_state.bin, made a fresh run's start (below)
};

// Reads `run_dir`/final_state.bin and checks that `next` differs from the case it was written for
// only in [tool], [run] and [output]; InputError naming the first other key that differs (with both
// values), a missing or foreign file, or another particle count. The state keeps every particle
// array, the solver's dt and its neighbour-list reference (so that, with no grain, the pass steps
// the bits of one uninterrupted run), and starts the rest afresh: the clock at t = 0, step 0; the
// supports' reaction, each particle's external work and the external part of its acceleration at
// zero (the first grain is gone); no grain state (the new grain starts with no contact history).
Continuation load_continuation(const std::filesystem::path& run_dir, const setup::Case& next);

}  // namespace scribesph::driver
