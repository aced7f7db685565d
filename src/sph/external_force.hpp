#pragma once
// A force on the particles from outside the continuum (the grain's contact). The solver calls it once
// per force evaluation; it adds forces (N) into `force` for the particles it touches and keeps its own
// record of the reaction (e.g. the force on the grain). The solver knows nothing else about it.
#include <cstdint>
#include <limits>
#include <span>

#include "core/vec3.hpp"
#include "sph/domain.hpp"
#include "sph/particles.hpp"

namespace scribesph::sph {

class ExternalForce {
 public:
  virtual ~ExternalForce() = default;
  // Moves the source to time t (the grain's position); called before evaluate at the same t.
  virtual void advance_to(double time) = 0;
  // Adds forces on the particles at positions x, velocities v (the state at `time`), `dt` being the
  // step that led there (for history-dependent laws such as friction).
  virtual void evaluate(const Particles& particles, double time, double dt, std::span<Vec3> force) = 0;
  // The largest time step (s) the force allows by itself for these particles, safety margin included:
  // Solver::stable_dt takes the smaller of it and the CFL step. No limit by default.
  virtual double stable_dt(const Particles& /*particles*/) const {
    return std::numeric_limits<double>::infinity();
  }
  // Domain decomposition (docs/mpi.md): the solver hands its Domain over before the first
  // evaluation; with one, evaluate() acts on the owned particles only and reduces its totals over
  // all processes. redistribute() moves the force's own per-particle state along a migration
  // (between Domain::plan and Domain::adopt). Forces without per-particle state need neither.
  virtual void use_domain(const Domain* /*domain*/) {}
  virtual void redistribute(const Domain& /*domain*/) {}
};

}  // namespace scribesph::sph
