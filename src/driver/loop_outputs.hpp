#pragma once
// The outputs as the time loop (driver/time_loop.hpp) calls them between steps: the tables
// (Sampler) and frames (FrameSchedule) of driver/run_outputs, the checkpoints of
// driver/run_checkpoints, and the words an error or a stop ends with. Two ways to feed the same
// writers:
//   LocalOutputs     the writers read this process's particles (a run on one process, CPU or GPU)
//   GatheredOutputs  a distributed run (docs/mpi.md): what a table, frame or checkpoint needs is
//                    gathered to rank 0 at the times a serial run writes it and written there by
//                    the serial writers, so the files are the serial run's byte for byte; frames
//                    may instead be one piece per process (RunOptions::frame_pieces)
// Calls marked collective are made alike on every process.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "driver/run_checkpoints.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "parallel/comm.hpp"
#include "parallel/decomposition.hpp"

namespace scribesph::driver {

class LoopOutputs {
 public:
  virtual ~LoopOutputs() = default;
  // Whether a sample or a frame is due at `time`, without taking it (a stepper whose state is
  // elsewhere brings the particles back first).
  virtual bool due(double time) const = 0;
  // The samples and frames due at `time`. Collective.
  virtual void write_if_due(const RunModel& model, double time) = 0;
  // Whether a checkpoint is due by simulated or wall time on this process (rank 0 keeps the
  // schedule; the loop agrees over the processes). Moves the simulated-time schedule on.
  virtual bool checkpoint_due(double time, double wall_seconds) = 0;
  // The checkpoint of the model and the outputs now. Collective.
  virtual void write_checkpoint(const RunModel& model, const WallClock& clock) = 0;
  // The end state into final_state.bin (output.final_state, docs/grinding.md). Collective.
  virtual void write_final_state(const RunModel& model, const WallClock& clock) = 0;
  // The final state, unless the last frame shows it. Collective.
  virtual void write_final(const RunModel& model, double time) = 0;
  // The rows written so far to the operating system (before a blow-up is reported).
  virtual void flush() = 0;
  // The end of the run: the tables closed (RunError on a write that failed).
  virtual void close() = 0;
  // The end of a blow-up message: the last good frame and the checkpoint note. Collective.
  virtual std::string blow_up_note() const = 0;
  // The RunInterrupted message of a stop at `steps`, `time` after the checkpoint just written.
  // Collective.
  virtual std::string stop_message(std::uint64_t steps, double time) const = 0;
  // An error met on this process alone (an output that cannot be written, the device), with what it
  // can say of the checkpoints without the other processes.
  virtual std::string annotate(const std::string& error) const = 0;
};

class LocalOutputs final : public LoopOutputs {
 public:
  LocalOutputs(Sampler& sampler, FrameSchedule& frames, Checkpoints& checkpoints)
      : sampler_(sampler), frames_(frames), checkpoints_(checkpoints) {}

  bool due(double time) const override { return sampler_.is_due(time) || frames_.is_due(time); }
  void write_if_due(const RunModel& model, double time) override;
  bool checkpoint_due(double time, double wall_seconds) override { return checkpoints_.due(time, wall_seconds); }
  void write_checkpoint(const RunModel& model, const WallClock& clock) override {
    checkpoints_.write(model, sampler_, frames_, clock);
  }
  void write_final_state(const RunModel& model, const WallClock& clock) override {
    checkpoints_.write_final_state(model, sampler_, frames_, clock);
  }
  void write_final(const RunModel& model, double time) override { frames_.write_final(model.particles(), time); }
  void flush() override { sampler_.flush(); }
  void close() override { sampler_.close(); }
  std::string blow_up_note() const override;
  std::string stop_message(std::uint64_t steps, double time) const override;
  std::string annotate(const std::string& error) const override;

 private:
  Sampler& sampler_;
  FrameSchedule& frames_;
  Checkpoints& checkpoints_;
};

class GatheredOutputs final : public LoopOutputs {
 public:
  // The writers (`sampler`, `frames`, `checkpoints`) on rank 0 only, null elsewhere. With `pieces`
  // (the output folder, on every process) frames are written as one piece per process and a .pvtu
  // instead of being gathered.
  GatheredOutputs(const parallel::Comm& comm, const parallel::Decomposition& domain,
                  const setup::OutputSettings& output, const RunModel& model, const io::OutputBookkeeping* restored,
                  Sampler* sampler, FrameSchedule* frames, Checkpoints* checkpoints,
                  std::optional<std::filesystem::path> pieces);

  bool due(double time) const override;
  void write_if_due(const RunModel& model, double time) override;
  bool checkpoint_due(double time, double wall_seconds) override {
    return checkpoints_ && checkpoints_->due(time, wall_seconds);
  }
  void write_checkpoint(const RunModel& model, const WallClock& clock) override;
  void write_final_state(const RunModel& model, const WallClock& clock) override;
  void write_final(const RunModel& model, double time) override;
  void flush() override {
    if (sampler_) sampler_->flush();
  }
  void close() override {
    if (sampler_) sampler_->close();
  }
  std::string blow_up_note() const override;
  std::string stop_message(std::uint64_t steps, double time) const override;
  std::string annotate(const std::string& error) const override { return error; }

 private:
  // The serial run's state, gathered into mirror_ and returned with the solver's and the grain's
  // (on rank 0; the others hold their share). Collective.
  struct GatheredState {
    sph::SolverCheckpoint solver;
    std::vector<contact::GrainContactState> grains;
    std::vector<const contact::GrainContactState*> grain_states() const {
      std::vector<const contact::GrainContactState*> states;
      for (const contact::GrainContactState& g : grains) states.push_back(&g);
      return states;
    }
  };
  GatheredState gather_state(const RunModel& model);
  void write_pieces(const RunModel& model, double t);
  std::size_t owned() const { return domain_.owned(); }

  const parallel::Comm& comm_;
  const parallel::Decomposition& domain_;
  Every samples_, frame_times_;  // the schedules of Sampler and FrameSchedule, on every process
  Sampler* sampler_;             // rank 0 only
  FrameSchedule* frames_;        // rank 0 only
  Checkpoints* checkpoints_;     // rank 0 only
  sph::Particles mirror_;        // rank 0: every particle at index = id (what was gathered last)
  std::vector<std::uint32_t> probes_;
  std::optional<std::filesystem::path> pieces_;
  std::size_t frames_written_;  // the same count as rank 0's FrameSchedule, on every process
  double last_frame_time_;
};

}  // namespace scribesph::driver
