#include "driver/relaxation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "driver/run_model.hpp"
#include "driver/solver_stepper.hpp"
#include "parallel/comm.hpp"
#include "sph/solver.hpp"

namespace scribesph::driver {
namespace {

// The case's workpiece and solver, without its grains and outputs, run for the relaxation's time.
setup::Case without_grains(const setup::Case& c) {
  setup::Case free = c;
  free.grains.clear();
  free.grain_list = false;
  free.run = setup::RunSettings{};
  free.run.end_time = c.continuation.relax_time;
  free.continuation = setup::ContinueSettings{};
  return free;
}

}  // namespace

RelaxationFigures relax_block(io::Checkpoint& state, const setup::Case& c, int threads) {
  const parallel::Comm& comm = parallel::Comm::world();
  if (comm.size() > 1) {
    throw InputError(fmt::format("{}: continue.relax_time: the relaxation between passes runs on one process; "
                                 "run the pass without mpirun, or without relax_time",
                                 c.source));
  }
  if (threads > 0) omp_set_num_threads(threads);
  RelaxationFigures f;
  f.time = c.continuation.relax_time;
  f.damping_time = f.time / setup::ContinueSettings::relax_damping_divisor;
  RunModel model(build_model(without_grains(c), nullptr), &state, nullptr);
  model.start(&state);
  f.kinetic_before = sph::energy_momentum(model.particles(), model.particles().size()).kinetic;
  SolverStepper stepper(model, comm, nullptr);
  while (stepper.time() < f.time) {
    const double dt = stepper.dt();
    stepper.advance();
    if (const std::optional<std::string> problem = stepper.blow_up()) {
      throw RunError(fmt::format("{}: continue.relax_time: the relaxation between the passes blew up: {}", c.source,
                                 *problem));
    }
    const double factor = std::exp(-dt / f.damping_time);
    sph::Particles& p = model.mutable_particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_eroded(i)) p.velocity[i] *= factor;
    }
    ++f.steps;
  }
  f.kinetic_after = sph::energy_momentum(model.particles(), model.particles().size()).kinetic;
  state.solver = model.solver().checkpoint();
  state.particles = model.particles();
  return f;
}

}  // namespace scribesph::driver
