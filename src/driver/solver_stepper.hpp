#pragma once
// The CPU solver as a Stepper (driver/stepper.hpp), on the threads of one process or, with a
// Decomposition, on several MPI processes (docs/mpi.md): the solver's stages do the halo exchanges,
// and what the loop asks between steps is reduced here over the processes, so that every process
// answers alike and the answers are a serial run's.
#include <cstddef>
#include <optional>
#include <string>

#include "driver/run_model.hpp"
#include "driver/stepper.hpp"
#include "parallel/comm.hpp"
#include "parallel/decomposition.hpp"

namespace scribesph::driver {

class SolverStepper final : public Stepper {
 public:
  // `domain` is the model's Decomposition in a distributed run, else nullptr.
  SolverStepper(RunModel& model, const parallel::Comm& comm, const parallel::Decomposition* domain);

  double time() const override { return model_.solver().time(); }
  std::uint64_t steps() const override { return model_.solver().steps(); }
  double dt() const override { return model_.solver().dt(); }
  void advance() override;
  void sync(Sync) override {}  // the solver steps the model's particles in place
  std::optional<std::string> blow_up() override;
  bool grain_has_left() override;
  nlohmann::json communication_figures(double loop_seconds) const override;

 private:
  std::size_t owned() const;
  std::optional<std::string> distributed_blow_up() const;

  RunModel& model_;
  const parallel::Comm& comm_;
  const parallel::Decomposition* domain_;
  // For the fault test (tests/mpi/run_identity.py): SCRIBESPH_FAULT_INJECTION="R:S" makes rank R
  // throw after step S, as a process failing on its own would.
  int fault_rank_ = -1;
  std::uint64_t fault_step_ = 0;
};

// The first words of a blow-up message: what went wrong, at which step and time, and where the
// particle with id `id` (local index `i`) is. `where` follows the time (" on the GPU backend").
std::string describe_blow_up(const RunModel& model, const std::string& quantity, std::uint64_t steps,
                             double time, std::size_t i, std::uint64_t id, const char* where = "");

}  // namespace scribesph::driver
