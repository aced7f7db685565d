#include "driver/time_loop.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "parallel/agree.hpp"

namespace scribesph::driver {

void TimeLoop::run_to_end() {
  std::optional<std::string> blow_up;
  try {
    blow_up = run();
    if (!blow_up) finish();
  } catch (const RunError& e) {
    // An output that cannot be written (a full disk, a removed folder), the device: say what survives.
    throw RunError(outputs_.annotate(e.what()));
  }
  if (blow_up) parallel::throw_shared(parallel::ErrorKind::run, *blow_up);
}

std::optional<std::string> TimeLoop::run() {
  while (true) {
    const double t = stepper_.time();
    const std::uint64_t steps = stepper_.steps();
    const bool end = t >= model_.end_time();
    const bool grain_check = steps % grain_check_interval == 0 && model_.grain() != nullptr;
    if (end || grain_check || outputs_.due(t)) stepper_.sync(Sync::fields);
    outputs_.write_if_due(model_, t);
    if (end) return std::nullopt;
    if (grain_check && stepper_.grain_has_left()) {
      model_.mark_grain_left();
      return std::nullopt;
    }
    // Checkpoints between steps, where the loop would start again on a restart. A signal may reach
    // the processes of a distributed run at different steps, and only rank 0 keeps the schedule:
    // the decisions are theirs together.
    const bool stopping = comm_.any(stop_.due(steps));
    if (comm_.any(outputs_.checkpoint_due(t, clock_.seconds())) || stopping) {
      stepper_.sync(Sync::checkpoint);
      outputs_.write_checkpoint(model_, clock_);
    }
    if (stopping) stop();
    stepper_.advance();
    if (const std::optional<std::string> bad = stepper_.blow_up()) {
      outputs_.flush();
      return fmt::format("{}; {}", *bad, outputs_.blow_up_note());
    }
    progress_.update(progress_state(), clock_.seconds());
  }
}

void TimeLoop::stop() {
  progress_.update(progress_state(), clock_.seconds(), true);
  parallel::throw_shared(parallel::ErrorKind::interrupted, outputs_.stop_message(stepper_.steps(), stepper_.time()));
}

// The final state is always in a frame, and in final_state.bin when the case asks for it.
void TimeLoop::finish() {
  outputs_.write_final(model_, stepper_.time());
  if (final_state_) {
    stepper_.sync(Sync::checkpoint);
    outputs_.write_final_state(model_, clock_);
  }
  progress_.update(progress_state(), clock_.seconds(), true);
  outputs_.close();
}

ProgressState TimeLoop::progress_state() const {
  ProgressState s{stepper_.steps(), stepper_.time(), stepper_.dt(), model_.particle_count(), {}, {}};
  if (const contact::GrainContact* grain = model_.grain()) {
    s.grain = grain->position(stepper_.time());
    s.fn = normal_force(grain->force_on_grain());
  }
  return s;
}

}  // namespace scribesph::driver
