#include "driver/time_loop.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::driver {

ProgressState progress_state(const RunModel& model, std::uint64_t steps, double time, double dt) {
  ProgressState s{steps, time, dt, model.particle_count(), {}, {}};
  if (const contact::GrainContact* grain = model.grain()) {
    s.grain = grain->position(time);
    s.fn = normal_force(grain->force_on_grain());
  }
  return s;
}

void TimeLoop::run_to_end() {
  std::optional<std::string> blow_up;
  try {
    blow_up = run();
    if (!blow_up) finish();
  } catch (const RunError& e) {
    // An output that cannot be written (a full disk, a removed folder): say what survives.
    throw RunError(fmt::format("{}; {}", e.what(), checkpoints_.note()));
  }
  if (blow_up) throw RunError(*blow_up);
}

std::optional<std::string> TimeLoop::run() {
  sph::Solver& solver = model_.solver();
  while (true) {
    sampler_.sample_if_due(model_);
    frames_.write_if_due(model_.particles(), solver.time());
    if (solver.time() >= model_.end_time()) return std::nullopt;
    if (solver.steps() % grain_check_interval == 0 && model_.grain_has_left()) {
      model_.mark_grain_left();
      return std::nullopt;
    }
    // Checkpoints between steps, where the loop would start again on a restart.
    const bool stopping = stop_.due(solver.steps());
    if (checkpoints_.due(solver.time(), clock_.seconds()) || stopping) {
      checkpoints_.write(model_, sampler_, frames_, clock_);
    }
    if (stopping) stop();
    solver.step();
    if (const std::optional<sph::BlowUp> bad = solver.check_health()) return blown_up(*bad);
    progress_.update(progress_state(model_, model_.solver().steps(), model_.solver().time(), model_.solver().dt()), clock_.seconds());
  }
}

void TimeLoop::stop() {
  progress_.update(progress_state(model_, model_.solver().steps(), model_.solver().time(), model_.solver().dt()), clock_.seconds(), true);
  const sph::Solver& solver = model_.solver();
  throw RunInterrupted(
      StopRule::message(solver.steps(), solver.time(), checkpoints_.file(), checkpoints_.folder()));
}

std::string TimeLoop::blown_up(const sph::BlowUp& bad) {
  sampler_.flush();
  const sph::Solver& solver = model_.solver();
  const sph::Particles& particles = model_.particles();
  const std::size_t i = bad.particle;
  const Vec3 x = particles.position[i];
  return fmt::format(
      "{} at step {}, t = {:.6g} s: particle {} (material '{}') at ({:.4g}, {:.4g}, {:.4g}) um; "
      "the last good frame is {}; {}",
      bad.quantity, solver.steps(), solver.time(), particles.id[i],
      model_.workpiece().material_names[particles.material[i]], x.x * 1e6, x.y * 1e6, x.z * 1e6,
      frames_.last().string(), checkpoints_.note());
}

// The final state is always in a frame.
void TimeLoop::finish() {
  frames_.write_final(model_.particles(), model_.solver().time());
  progress_.update(progress_state(model_, model_.solver().steps(), model_.solver().time(), model_.solver().dt()), clock_.seconds(), true);
  sampler_.close();
}

}  // namespace scribesph::driver
