#include "driver/run_checkpoints.hpp"

#include <fmt/format.h>

#include <cmath>

#include "driver/run_folder.hpp"
#include "driver/run_model.hpp"

namespace scribesph::driver {

Checkpoints::Checkpoints(const RunFolder& folder, std::optional<double> interval, double wall_interval,
                         const RestartPoint* restart)
    : dir_(folder.dir),
      file_(folder.dir / io::checkpoint_file_name),
      resolved_case_(folder.resolved_case),
      book_(restart ? restart->checkpoint.output : io::OutputBookkeeping{}),
      schedule_(interval.value_or(INFINITY), restart ? book_.next_checkpoint_time : interval.value_or(INFINITY)),
      wall_interval_(wall_interval) {
  if (restart) time_ = restart->checkpoint.solver.time;
}

bool Checkpoints::due(double time, double wall_seconds) {
  const bool by_time = schedule_.take(time);
  const bool by_wall = wall_interval_ > 0.0 && wall_seconds - last_wall_ >= wall_interval_;
  return by_time || by_wall;
}

void Checkpoints::write(const RunModel& model, Sampler& sampler, const FrameSchedule& frames,
                        const WallClock& clock) {
  write(model.particles(), model.solver().checkpoint(), model.grain_states(), sampler, frames, clock);
}

void Checkpoints::write(const sph::Particles& particles, const sph::SolverCheckpoint& solver,
                        std::span<const contact::GrainContactState* const> grains, Sampler& sampler, const FrameSchedule& frames,
                        const WallClock& clock) {
  write_to(file_, particles, solver, grains, sampler, frames, clock);
  time_ = solver.time;
  last_wall_ = clock.seconds();
}

void Checkpoints::write_final_state(const RunModel& model, Sampler& sampler, const FrameSchedule& frames,
                                    const WallClock& clock) {
  write_final_state(model.particles(), model.solver().checkpoint(), model.grain_states(), sampler, frames, clock);
}

void Checkpoints::write_final_state(const sph::Particles& particles, const sph::SolverCheckpoint& solver,
                                    std::span<const contact::GrainContactState* const> grains, Sampler& sampler,
                                    const FrameSchedule& frames, const WallClock& clock) {
  write_to(dir_ / io::final_state_file_name, particles, solver, grains, sampler, frames, clock);
}

void Checkpoints::write_to(const std::filesystem::path& file, const sph::Particles& particles,
                           const sph::SolverCheckpoint& solver, std::span<const contact::GrainContactState* const> grains,
                           Sampler& sampler, const FrameSchedule& frames, const WallClock& clock) {
  // The tables' rows reach the disk first, then the checkpoint that counts them: a crash in between
  // leaves rows the restart cuts off, never a checkpoint that counts rows that are not there.
  sampler.sync();
  frames.record(book_);
  sampler.record(book_);
  book_.next_checkpoint_time = schedule_.next();
  book_.wall_seconds = clock.run_seconds();
  io::write_checkpoint(file, resolved_case_, particles, solver, grains, book_);
}

std::string Checkpoints::note() const {
  return time_ ? fmt::format("the last checkpoint, {} (t = {:.6g} s), is intact: continue with 'scribesph run "
                             "--restart {}'",
                             file_.string(), *time_, dir_.string())
               : std::string("no checkpoint was written yet");
}

}  // namespace scribesph::driver
