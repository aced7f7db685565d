#pragma once
// The time loop of a run: between steps, what is due (a sample of the tables, a frame, a checkpoint,
// a stop), then a step and the check that it stayed healthy, then the progress line; at the end the
// final frame and the tables closed. It owns no output itself: the model, the outputs, the
// checkpoints, the stop rule and the progress line are the pieces it calls (driver/run_model,
// run_outputs, run_checkpoints, stop_request, progress), so another loop (over MPI ranks, on a GPU)
// can put the same pieces around its own step.
#include <cstdint>
#include <optional>
#include <string>

#include "driver/progress.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "driver/stop_request.hpp"

namespace scribesph::driver {

// Steps between the checks whether the grain has left the workpiece (an O(n) pass over the
// particles); a multiple of the step count, so a restarted run, a distributed one and one on the GPU
// check at the same steps as a serial one.
inline constexpr std::uint64_t grain_check_interval = 64;

// The progress line's figures of `model` at a step, time and dt (the CPU solver's or the device's).
ProgressState progress_state(const RunModel& model, std::uint64_t steps, double time, double dt);

class TimeLoop {
 public:
  TimeLoop(RunModel& model, Sampler& sampler, FrameSchedule& frames, Checkpoints& checkpoints,
           const StopRule& stop, Progress& progress, const WallClock& clock)
      : model_(model), sampler_(sampler), frames_(frames), checkpoints_(checkpoints), stop_(stop),
        progress_(progress), clock_(clock) {}

  // Steps the model to its end time and closes the outputs. Throws RunInterrupted after a
  // checkpoint on a stop; RunError when the run blows up (after flushing the tables) or an output
  // cannot be written, the message ending with Checkpoints::note().
  void run_to_end();

 private:
  // The loop itself: nullopt at the end time, else the message of a blow-up.
  std::optional<std::string> run();
  [[noreturn]] void stop();
  std::string blown_up(const sph::BlowUp& bad);
  void finish();

  RunModel& model_;
  Sampler& sampler_;
  FrameSchedule& frames_;
  Checkpoints& checkpoints_;
  const StopRule& stop_;
  Progress& progress_;
  const WallClock& clock_;
};

}  // namespace scribesph::driver
