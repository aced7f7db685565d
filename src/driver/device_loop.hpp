#pragma once
// The time loop of a run on the GPU backend (`run --device gpu`): the same pieces as TimeLoop
// (driver/time_loop.hpp: the outputs, checkpoints, stop rule and progress line) around the device's
// step. The device holds the state; it is copied back to the CPU's particles only when something
// reads them: a sample or frame due, the end of the run, the check whether the grain has left (every
// 64 steps, as on the CPU), a checkpoint (with the neighbour-list reference: restarts continue on
// either device), or a blow-up the device has flagged (then the CPU's own check describes it).
#include <optional>
#include <string>

#include "driver/progress.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "driver/stop_request.hpp"
#include "gpu/device_solver.hpp"

namespace scribesph::driver {

class DeviceTimeLoop {
 public:
  DeviceTimeLoop(RunModel& model, gpu::DeviceSolver& device, Sampler& sampler, FrameSchedule& frames,
                 Checkpoints& checkpoints, const StopRule& stop, Progress& progress, const WallClock& clock)
      : model_(model), device_(device), sampler_(sampler), frames_(frames), checkpoints_(checkpoints), stop_(stop),
        progress_(progress), clock_(clock) {}

  // As TimeLoop::run_to_end.
  void run_to_end();

 private:
  std::optional<std::string> run();
  void copy_back(bool full);
  [[noreturn]] void stop();
  std::string blown_up(const sph::BlowUp& bad);
  ProgressState progress_state() const;

  RunModel& model_;
  gpu::DeviceSolver& device_;
  Sampler& sampler_;
  FrameSchedule& frames_;
  Checkpoints& checkpoints_;
  const StopRule& stop_;
  Progress& progress_;
  const WallClock& clock_;
};

}  // namespace scribesph::driver
