#include "driver/device_stepper.hpp"

#include <stdexcept>
#include <utility>

#include "core/error.hpp"
#include "driver/solver_stepper.hpp"

namespace scribesph::driver {
namespace {

// `f`, with the device's own errors (std::runtime_error from CUDA or the cell grid) as RunErrors.
template <class F>
auto on_device(F&& f) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const RunError&) {
    throw;
  } catch (const RunInterrupted&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw RunError(e.what());
  }
}

}  // namespace

DeviceStepper::DeviceStepper(RunModel& model, bool on_host) : model_(model) {
  if (model.grain()) grain_.emplace(*model.grain());
  gpu::BackendInput input = gpu::backend_input(model.solver(), model.particles(), model.grain());
  gpu::GrainHooks* hooks = grain_ ? &*grain_ : nullptr;
  device_ = on_host ? gpu::make_host_backend(std::move(input), hooks) : gpu::make_cuda_backend(std::move(input), hooks);
}

void DeviceStepper::advance() {
  on_device([&] { device_->step(); });
}

void DeviceStepper::sync(Sync what) {
  on_device([&] {
    gpu::copy_back(*device_, model_.mutable_particles(), model_.solver(), model_.grain(), what == Sync::checkpoint);
  });
}

std::optional<std::string> DeviceStepper::blow_up() {
  const double first_dt = model_.solver().first_dt();
  const bool collapsed = first_dt > 0.0 && device_->dt() < model_.solver().parameters().min_dt_fraction * first_dt;
  const bool flagged = on_device([&] { return device_->first_problem() < model_.particles().size(); });
  if (!flagged && !collapsed) return std::nullopt;
  sync(Sync::fields);
  const std::optional<sph::BlowUp> bad = model_.solver().check_health();
  if (!bad) return std::nullopt;
  return describe_blow_up(model_, bad->quantity, device_->steps(), device_->time(), bad->particle,
                          model_.particles().id[bad->particle], " on the GPU backend");
}

}  // namespace scribesph::driver
