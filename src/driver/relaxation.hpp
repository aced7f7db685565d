#pragma once
// A damped relaxation between two passes (`[continue] relax_time`, docs/grinding.md): the block a
// first pass left, stepped with no grain while its velocities are damped, so that the second grain
// does not meet the first pass's ringing.
#include <cstdint>

#include "io/checkpoint.hpp"
#include "setup/case.hpp"

namespace scribesph::driver {

struct RelaxationFigures {
  double time = 0.0;                   // s stepped
  std::uint64_t steps = 0;
  double damping_time = 0.0;           // s, the velocities' time constant
  double kinetic_before = 0.0;         // J, the particles still in the model
  double kinetic_after = 0.0;          // J
};

// Steps `state` (an end state, its clock not yet reset) for c.continuation.relax_time with the case's
// workpiece and solver and no grain. After each step every particle still in the model has its
// velocity multiplied by exp(-dt / tau), tau = relax_time / ContinueSettings::relax_damping_divisor:
// a velocity-proportional damping whose energy loss is not counted (the pass's energy account starts
// after it). The eroded particles fly on undamped. `state` then holds the relaxed particles and the
// solver's state after the last step. On one process only (InputError under several MPI ranks);
// RunError naming the step when it blows up.
RelaxationFigures relax_block(io::Checkpoint& state, const setup::Case& c, int threads);

}  // namespace scribesph::driver
