#pragma once
// The end of a run that reached its end time: the RunSummary the command line prints, and
// summary.json (the force figures, the model's size, the run's cost, the build, the case hash) and
// forces.png in the output folder. Fields and their meaning: docs/outputs.md.
#include <nlohmann/json_fwd.hpp>

#include "driver/run_case.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "setup/case.hpp"

namespace scribesph::driver {

// Writes summary.json (and forces.png when options.plot and there is a grain) into `dir`.
RunSummary summarise_run(const setup::Case& c, const RunOptions& options, const RunModel& model,
                         const Sampler& sampler, const FrameSchedule& frames, const WallClock& clock,
                         const std::filesystem::path& dir, bool restarted, const EndChecks& checks,
                         const nlohmann::json* mpi = nullptr);

}  // namespace scribesph::driver
