#pragma once
// A pass continued on the end state of another run (`scribesph run CASE --continue-from RUN_DIR`,
// docs/grinding.md): the workpiece as the first pass left it, a new grain, run and outputs.
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "driver/relaxation.hpp"
#include "io/checkpoint.hpp"
#include "setup/case.hpp"

namespace scribesph::driver {

// The eroded particles a pass stopped before it began (`[continue] drop_debris`).
struct DroppedDebris {
  std::uint64_t count = 0;
  double mass = 0.0;            // kg
  double kinetic_energy = 0.0;  // J, taken out of the model
};

struct Continuation {
  std::filesystem::path from;  // the run folder continued
  io::Checkpoint state;        // its final_state.bin, made a fresh run's start (below)
  double first_end_time = 0.0;          // s, the continued run's clock at its end
  std::string first_case_hash;          // its summary.json case_hash (empty when it has none)
  std::optional<DroppedDebris> debris;  // with drop_debris
  std::optional<RelaxationFigures> relaxation;  // with relax_time
  double lateral_shift = 0.0;           // m, the pass's grains moved along +y ([continue])

  // summary.json's `continuation` (docs/outputs.md).
  nlohmann::json record() const;
};

// Why `next` cannot continue a run of `first` (the first key other than [tool], [tools], [run],
// [output] and [continue] whose value differs, with both values), as an InputError naming
// next.source and `first_source`; nothing when it can. Both cases are compared as resolved.
void check_continues(const setup::Case& first, const setup::Case& next, const std::string& first_source);

// A case that is not a continued pass must leave [continue] at its defaults (InputError naming the
// first key set).
void check_not_continued(const setup::Case& c);

// Reads `run_dir`/final_state.bin and checks that `next` differs from the case it was written for
// only in [tool], [run] and [output]; InputError naming the first other key that differs (with both
// values), a missing or foreign file, or another particle count. The state keeps every particle
// array, the solver's dt and its neighbour-list reference (so that, with no grain, the pass steps
// the bits of one uninterrupted run), and starts the rest afresh: the clock at t = 0, step 0; the
// supports' reaction, each particle's external work and the external part of its acceleration at
// zero (the first grain is gone); no grain state (the new grain starts with no contact history).
// With [continue] relax_time, the block is relaxed first (relax_block, on `threads` OpenMP threads,
// 0: the default) and the clock reset after; with drop_debris, the eroded particles are then stopped
// where they are (Continuation::debris); `next`'s [continue] groove_width, when
// left to be measured, is the groove.width_m of `run_dir`/summary.json, written into `next` (so that
// its resolved case, and a restart, keep it); InputError when groove_offset needs a width and the
// run left no groove.
Continuation load_continuation(const std::filesystem::path& run_dir, setup::Case& next, int threads = 0);

}  // namespace scribesph::driver
