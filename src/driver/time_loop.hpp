#pragma once
// The one time loop of every run: on the threads of one process, on several MPI processes, on the
// GPU. Between steps, what is due at the current time (the tables and frames, the end of the run,
// the end of the cut, a checkpoint, a stop), then a step of the stepper (driver/stepper.hpp) and
// the check that it stayed healthy, then the progress line; at the end the final frame and the
// tables closed. It owns no output: the outputs (driver/loop_outputs), the stop rule
// (driver/stop_request) and the progress line (driver/progress) are the pieces it calls, and every
// decision that the processes of a distributed run must take together goes through parallel::Comm
// (on one process, the identity), so the loop reads the same on one process or many.
#include <cstdint>
#include <optional>
#include <string>

#include "driver/loop_outputs.hpp"
#include "driver/progress.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/run_model.hpp"
#include "driver/stepper.hpp"
#include "driver/stop_request.hpp"
#include "parallel/comm.hpp"

namespace scribesph::driver {

// Steps between the checks whether the grain has left the workpiece (an O(n) pass over the
// particles); a multiple of the step count, so a restarted run, a distributed one and one on the GPU
// check at the same steps as a serial one.
inline constexpr std::uint64_t grain_check_interval = 64;

class TimeLoop {
 public:
  // `final_state`: the end state also goes to final_state.bin (output.final_state).
  TimeLoop(RunModel& model, Stepper& stepper, LoopOutputs& outputs, const StopRule& stop, Progress& progress,
           const WallClock& clock, const parallel::Comm& comm, bool final_state = false)
      : model_(model), stepper_(stepper), outputs_(outputs), stop_(stop), progress_(progress), clock_(clock),
        comm_(comm), final_state_(final_state) {}

  // Steps the model to its end time (or the end of the cut) and closes the outputs. Throws
  // RunInterrupted after a checkpoint on a stop; RunError when the run blows up (after flushing the
  // tables) or an output cannot be written, the message ending with what survives (the last good
  // frame, the checkpoint note).
  void run_to_end();

 private:
  // The loop itself: nullopt at the end, else the message of a blow-up.
  std::optional<std::string> run();
  [[noreturn]] void stop();
  void finish();
  ProgressState progress_state() const;

  RunModel& model_;
  Stepper& stepper_;
  LoopOutputs& outputs_;
  const StopRule& stop_;
  Progress& progress_;
  const WallClock& clock_;
  const parallel::Comm& comm_;
  bool final_state_;
};

}  // namespace scribesph::driver
