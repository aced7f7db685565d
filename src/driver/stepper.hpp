#pragma once
// The stepping interface: what the one time loop (driver/time_loop.hpp) asks of whatever advances a
// run's model. Two implementations:
//   SolverStepper (driver/solver_stepper.hpp)  the CPU solver on the threads of one process, or on
//                                              several MPI processes (the same solver with a
//                                              Decomposition: halo exchanges inside its stages)
//   DeviceStepper (driver/device_stepper.hpp)  the GPU backend (`run --device gpu|gpu-on-host`)
// The loop does not know which it drives, nor whether it runs on one process or many: a stepper's
// collective calls (blow_up, grain_has_left) give the same answer on every process, and the loop's
// own decisions go through parallel::Comm.
//
// The stable time step is the solver's (sph/time_step.hpp): computed at the end of each step, in the
// same pass over the particles that finishes it, and taken by the next advance(); dt() reports it.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace scribesph::driver {

// What the loop needs of the stepper's state in the RunModel's particles before it reads them: the
// fields for a sample, a frame or the end-of-cut test; everything a checkpoint holds.
enum class Sync { fields, checkpoint };

class Stepper {
 public:
  virtual ~Stepper() = default;

  // The clock: simulated time, steps taken, and the step the next advance() takes.
  virtual double time() const = 0;
  virtual std::uint64_t steps() const = 0;
  virtual double dt() const = 0;

  // One step of dt().
  virtual void advance() = 0;
  // Brings the RunModel's particles (and, for a checkpoint, the solver's and grain's restart state)
  // up to date with the stepper's: nothing to do where the solver steps them in place.
  virtual void sync(Sync what) = 0;
  // After a step: the first thing that went wrong ("NaN velocity at step 12, t = ... s: particle 7
  // (material 'sic') at (x, y, z) um"), or nullopt. Collective.
  virtual std::optional<std::string> blow_up() = 0;
  // Whether the cut is over: the grain can meet no particle again, or an indentation's unloading
  // has lost contact (RunModel::grain_has_left). Collective; the fields synced first.
  virtual bool grain_has_left() = 0;
  // summary.json's "mpi" block of a distributed run (null otherwise), `loop_seconds` being this
  // process's time in the loop. Collective.
  virtual nlohmann::json communication_figures(double loop_seconds) const = 0;
};

}  // namespace scribesph::driver
