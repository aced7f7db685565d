#pragma once
// The run's output folder, prepared before the time loop: which folder (the case's
// output.directory, or --out, which a restart may only repeat), the checks that it can take the run
// (free space for the first frames and checkpoints, creatable, writable, not holding an earlier
// result unless forced) and the resolved case.toml a new run writes there first. Everything here
// fails with InputError naming the case file and the key the folder came from.
#include <filesystem>
#include <string>

#include "driver/run_case.hpp"
#include "setup/case.hpp"

namespace scribesph::driver {

// The case a run computes: `input`, or the checkpoint's on a restart, with --out applied.
setup::Case case_to_run(const setup::Case& input, const RunOptions& options, const RestartPoint* restart);

struct RunFolder {
  std::filesystem::path dir;
  std::string resolved_case;  // io::write_resolved_case of the case run (what checkpoints carry)
};

// Prepares c.output.directory for a run of `particles` particles (a restart's folder already holds
// the run's files and is reused; its case.toml is left as it is).
RunFolder prepare_output(const setup::Case& c, const RunOptions& options, std::size_t particles,
                         const RestartPoint* restart);

}  // namespace scribesph::driver
