#pragma once
// The stable time step of the explicit integrator, written once for the CPU solver
// (Solver::stable_dt) and the GPU backend (gpu/backend.hpp):
//   dt = min(cfl · min_i h / (c_i + |v_i|), dt_external)
// over the particles still in the sums, the CFL condition on the fastest signal (sound plus
// particle speed) with dt_external the grain's penalty-contact limit (docs/stability.md; +inf
// without a grain). Each backend reduces the minimum of particle_time_step in its own way (an
// exact operation, so the same in any order), then calls stable_time_step.
#include <cmath>

#include "core/hd.hpp"

namespace scribesph::sph {

// The CFL time step of one particle, h / (c + |v|); +inf for a particle at rest in a medium without
// sound speed.
SCRIBESPH_HD inline double particle_time_step(double h, double sound_speed, double speed) {
  const double c = sound_speed + speed;
  return c > 0.0 ? h / c : INFINITY;
}

// cfl times the smallest particle_time_step, capped by the external limit (std::min's choice: the
// cap only where it is smaller).
SCRIBESPH_HD inline double stable_time_step(double cfl, double min_particle_time_step, double external_dt) {
  const double cfl_dt = cfl * min_particle_time_step;
  return external_dt < cfl_dt ? external_dt : cfl_dt;
}

}  // namespace scribesph::sph
