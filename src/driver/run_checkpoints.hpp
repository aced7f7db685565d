#pragma once
// Checkpoint bookkeeping of a run: when the next checkpoint is due (every
// output.checkpoint_interval of simulated time, every RunOptions::checkpoint_wall_seconds of wall
// time), writing it (the tables' rows reach the disk first, then the checkpoint that counts them)
// with the outputs' bookkeeping a restart continues from, and the note an error message ends with
// saying which checkpoint is intact. Also the run's wall clock, which a checkpoint carries on to the
// run that continues from it.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include "driver/run_case.hpp"
#include "driver/run_outputs.hpp"
#include "io/checkpoint.hpp"

namespace scribesph::driver {

class RunModel;
struct RunFolder;

// Wall time of a run: that spent before the checkpoint it continues from, plus this process's since
// the clock was made.
class WallClock {
 public:
  explicit WallClock(const RestartPoint* restart)
      : before_(restart ? restart->checkpoint.output.wall_seconds : 0.0), start_(std::chrono::steady_clock::now()) {}
  // s since the clock was made.
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // s of the whole run, restarts included.
  double run_seconds() const { return before_ + seconds(); }

 private:
  double before_;
  std::chrono::steady_clock::time_point start_;
};

class Checkpoints {
 public:
  // Checkpoints into folder.dir / io::checkpoint_file_name; with `restart`, continuing the
  // bookkeeping (and the schedule) of the checkpoint restarted from.
  Checkpoints(const RunFolder& folder, std::optional<double> interval, double wall_interval,
              const RestartPoint* restart);

  // True when a checkpoint is due by simulated time (which moves the schedule on) or by wall time
  // (`wall_seconds` of this process's clock).
  bool due(double time, double wall_seconds);
  // Writes a checkpoint of the model and the outputs now.
  void write(const RunModel& model, Sampler& sampler, const FrameSchedule& frames, const WallClock& clock);
  // The same from a state given part by part (a distributed run's, gathered on rank 0).
  void write(const sph::Particles& particles, const sph::SolverCheckpoint& solver,
             std::span<const contact::GrainContactState* const> grains, Sampler& sampler, const FrameSchedule& frames,
             const WallClock& clock);
  // The run's end state, as a checkpoint, into folder.dir / io::final_state_file_name
  // (output.final_state, docs/grinding.md); the restart point stays the last checkpoint.
  void write_final_state(const RunModel& model, Sampler& sampler, const FrameSchedule& frames,
                         const WallClock& clock);
  void write_final_state(const sph::Particles& particles, const sph::SolverCheckpoint& solver,
                         std::span<const contact::GrainContactState* const> grains, Sampler& sampler, const FrameSchedule& frames,
                         const WallClock& clock);

  const std::filesystem::path& file() const { return file_; }
  const std::filesystem::path& folder() const { return dir_; }
  // The end of an error message: the last checkpoint written or restarted from and how to continue
  // from it, or that there is none yet.
  std::string note() const;

 private:
  // Writes the state and the outputs' bookkeeping into `file`.
  void write_to(const std::filesystem::path& file, const sph::Particles& particles,
                const sph::SolverCheckpoint& solver, std::span<const contact::GrainContactState* const> grains, Sampler& sampler,
                const FrameSchedule& frames, const WallClock& clock);

  std::filesystem::path dir_, file_;
  std::string resolved_case_;
  io::OutputBookkeeping book_;
  Every schedule_;
  double wall_interval_;
  double last_wall_ = 0.0;                // this process's wall clock at the last checkpoint
  std::optional<double> time_;            // of the last checkpoint written or restarted from
};

}  // namespace scribesph::driver
