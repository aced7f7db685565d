#include "driver/device_loop.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "driver/time_loop.hpp"
#include "gpu/device_setup.hpp"

namespace scribesph::driver {

void DeviceTimeLoop::run_to_end() {
  std::optional<std::string> blow_up;
  try {
    blow_up = run();
    if (!blow_up) {
      frames_.write_final(model_.particles(), device_.time());
      progress_.update(progress_state(), clock_.seconds(), true);
      sampler_.close();
    }
  } catch (const RunError& e) {
    throw RunError(fmt::format("{}; {}", e.what(), checkpoints_.note()));
  } catch (const std::runtime_error& e) {  // the device (a CUDA error, the cell grid)
    if (dynamic_cast<const InputError*>(&e) || dynamic_cast<const RunInterrupted*>(&e)) throw;
    throw RunError(fmt::format("{}; {}", e.what(), checkpoints_.note()));
  }
  if (blow_up) throw RunError(*blow_up);
}

void DeviceTimeLoop::copy_back(bool full) {
  gpu::copy_back(device_, model_.mutable_particles(), model_.solver(), model_.grain(), full);
}

std::optional<std::string> DeviceTimeLoop::run() {
  const sph::SolverParameters& parameters = model_.solver().parameters();
  const std::size_t n = model_.particles().size();
  while (true) {
    const double t = device_.time();
    const std::uint64_t steps = device_.steps();
    const bool end = t >= model_.end_time();
    const bool grain_check = steps % grain_check_interval == 0 && model_.grain() != nullptr;
    if (sampler_.is_due(t) || frames_.is_due(t) || end || grain_check) copy_back(false);
    sampler_.sample_if_due(model_);
    frames_.write_if_due(model_.particles(), t);
    if (end) return std::nullopt;
    if (grain_check && model_.grain_has_left()) {
      model_.mark_grain_left();
      return std::nullopt;
    }
    const bool stopping = stop_.due(steps);
    if (checkpoints_.due(t, clock_.seconds()) || stopping) {
      copy_back(true);
      checkpoints_.write(model_, sampler_, frames_, clock_);
    }
    if (stopping) stop();
    device_.step();
    const double first_dt = model_.solver().first_dt();
    const bool collapsed = first_dt > 0.0 && device_.dt() < parameters.min_dt_fraction * first_dt;
    if (device_.first_problem() < n || collapsed) {
      copy_back(false);
      if (const std::optional<sph::BlowUp> bad = model_.solver().check_health()) return blown_up(*bad);
    }
    progress_.update(progress_state(), clock_.seconds());
  }
}

void DeviceTimeLoop::stop() {
  progress_.update(progress_state(), clock_.seconds(), true);
  throw RunInterrupted(StopRule::message(device_.steps(), device_.time(), checkpoints_.file(), checkpoints_.folder()));
}

std::string DeviceTimeLoop::blown_up(const sph::BlowUp& bad) {
  sampler_.flush();
  const sph::Particles& particles = model_.particles();
  const std::size_t i = bad.particle;
  const Vec3 x = particles.position[i];
  return fmt::format(
      "{} at step {}, t = {:.6g} s on the GPU backend: particle {} (material '{}') at ({:.4g}, {:.4g}, {:.4g}) um; "
      "the last good frame is {}; {}",
      bad.quantity, device_.steps(), device_.time(), particles.id[i],
      model_.workpiece().material_names[particles.material[i]], x.x * 1e6, x.y * 1e6, x.z * 1e6,
      frames_.last().string(), checkpoints_.note());
}

ProgressState DeviceTimeLoop::progress_state() const {
  return driver::progress_state(model_, device_.steps(), device_.time(), device_.dt());
}

}  // namespace scribesph::driver
