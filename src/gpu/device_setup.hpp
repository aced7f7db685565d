#pragma once
// Between the CPU solver and the GPU backend: what the backend cannot do yet (refused before
// anything is written, naming the key), the backend's input from the CPU solver after its
// initialise() or restore(), and the state copied back for the outputs.
#include <memory>
#include <string>
#include <vector>

#include "contact/grain_contact.hpp"
#include "gpu/device_solver.hpp"
#include "material/model.hpp"
#include "sph/particles.hpp"
#include "sph/solver.hpp"

namespace scribesph::gpu {

// Empty when the backend can run this model, else one line naming the case key it cannot do
// (a material model without a point model in material/model_list.hpp, an STL grain or a
// non-convex grain mesh).
std::string unsupported_on_device(const std::vector<std::unique_ptr<material::Model>>& materials,
                                  const std::vector<std::string>& material_names, const contact::GrainContact* grain);

// The grain for the backend: its path and bookkeeping stay on the host (contact::GrainContact).
class HostGrain final : public GrainHooks {
 public:
  explicit HostGrain(contact::GrainContact& grain) : grain_(grain) {}
  Vec3 translation(double time) const override { return grain_.translation(time); }
  Vec3 velocity(double time) const override { return grain_.velocity(time); }
  bool released() const override { return grain_.released(); }
  void record(double time, const Vec3& force_on_particles, double spring_energy, std::size_t contacts,
              double max_penetration) override {
    grain_.record_evaluation(time, force_on_particles, spring_energy, contacts, max_penetration);
  }
  double stable_dt(double min_mass) const override { return grain_.stable_dt_for_mass(min_mass); }

 private:
  contact::GrainContact& grain_;
};

// The backend's input from a solver that has been initialised (or restored) on the CPU.
BackendInput backend_input(const sph::Solver& solver, const sph::Particles& particles,
                           const contact::GrainContact* grain);

// The device's state into the CPU's particles, solver clock and grain. `full` also gives the
// solver its neighbour-list reference and the supports' impulse and the grain its per-particle
// state (what a checkpoint needs; it rebuilds the CPU's lists); without it only the particles and
// the clock (what samples, frames and the end-of-run checks read).
void copy_back(const DeviceSolver& device, sph::Particles& particles, sph::Solver& solver,
               contact::GrainContact* grain, bool full);

}  // namespace scribesph::gpu
