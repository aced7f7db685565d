#pragma once
// The GPU backend as a Stepper (driver/stepper.hpp; `run --device gpu|gpu-on-host`, docs/gpu.md).
// The device holds the state; sync() copies it back into the RunModel's particles only when the loop
// reads them (a sample or frame due, the end, the end-of-cut test every grain_check_interval steps,
// a checkpoint with the neighbour-list reference so that a restart continues on either device), and
// a blow-up the device has flagged is described by the CPU solver's own check after a copy back.
// An error of the device (a CUDA error, the cell grid) becomes a RunError.
#include <memory>
#include <optional>
#include <string>

#include "driver/run_model.hpp"
#include "driver/stepper.hpp"
#include "gpu/device_setup.hpp"
#include "gpu/device_solver.hpp"

namespace scribesph::driver {

class DeviceStepper final : public Stepper {
 public:
  // The backend set up from `model`'s solver after RunModel::start: on the CUDA device, or with
  // `on_host` on the host executor.
  DeviceStepper(RunModel& model, bool on_host);

  double time() const override { return device_->time(); }
  std::uint64_t steps() const override { return device_->steps(); }
  double dt() const override { return device_->dt(); }
  void advance() override;
  void sync(Sync what) override;
  std::optional<std::string> blow_up() override;
  bool grain_has_left() override { return model_.grain_has_left(model_.particles().size()); }
  nlohmann::json communication_figures(double) const override { return nullptr; }

 private:
  RunModel& model_;
  std::optional<gpu::HostGrain> grain_;
  std::unique_ptr<gpu::DeviceSolver> device_;
};

}  // namespace scribesph::driver
