#pragma once
// The model a run steps: the workpiece's particles and materials, the grain and its contact, and the
// solver over them, built from the case or restored from a checkpoint. Built in two stages so that
// everything that can fail on input fails before the first file is written: build_model() makes the
// parts (and checks a checkpoint against them), RunModel then puts the solver over them once the
// output folder is ready, with the checkpoint's particles and grain in place of the set-up's.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "contact/grain_contact.hpp"
#include "contact/grain_set.hpp"
#include "core/vec3.hpp"
#include "driver/run_case.hpp"
#include "setup/build.hpp"
#include "setup/case.hpp"
#include "setup/grain.hpp"
#include "sph/solver.hpp"

namespace scribesph::parallel {
class Decomposition;
}

namespace scribesph::driver {

// What a case builds, before anything is written.
struct ModelParts {
  setup::Workpiece workpiece;
  std::vector<setup::Grain> grains;  // none, the [tool] grain, or the [[tools]] grains in order
  // Probes follow the particles nearest to them at t = 0, found in the set-up's particles (on a
  // restart, before they are replaced by the checkpoint's, which have moved).
  std::vector<std::size_t> probes;
  // The run ends at end_time or when every grain has travelled run.travel, whichever comes first.
  double end_time = 0.0;
  int levels = 1;  // workpiece.grading.levels
};

// Builds the workpiece and the grains of `c` and the run's end. With `restart`, the checkpoint must
// hold as many particles as the case builds and one grain state per grain of the case (InputError
// naming the checkpoint otherwise).
ModelParts build_model(const setup::Case& c, const RestartPoint* restart);

class RunModel {
 public:
  // The solver over `parts`; with `state` (a restart's checkpoint, a continued pass's end state),
  // its particles and grain states, if it has them (moved out of it), replace the set-up's first.
  // With `decomposition` (a distributed run, docs/mpi.md) the particles are cut down to this
  // process's share first and the solver advances those.
  RunModel(ModelParts parts, io::Checkpoint* state, parallel::Decomposition* decomposition = nullptr);
  RunModel(const RunModel&) = delete;  // the solver holds references to the particles and the grain
  RunModel& operator=(const RunModel&) = delete;

  // Before the first step: the solver's state restored from `state`, its initial state without.
  void start(const io::Checkpoint* state);

  sph::Solver& solver() { return *solver_; }
  const sph::Solver& solver() const { return *solver_; }
  // This process's particles: all of them, except in a distributed run.
  const sph::Particles& particles() const { return workpiece_.particles; }
  // For the GPU backend's copies back (driver/device_stepper).
  sph::Particles& mutable_particles() { return workpiece_.particles; }
  // The model's particles, on all processes together.
  std::size_t particle_count() const { return particle_count_; }
  // The first grain (the only one of a [tool] case), nullptr without; grain k of several.
  contact::GrainContact* grain() { return grains_.empty() ? nullptr : grains_.front().contact.get(); }
  const contact::GrainContact* grain() const { return grains_.empty() ? nullptr : grains_.front().contact.get(); }
  std::size_t grain_count() const { return grains_.size(); }
  contact::GrainContact& grain(std::size_t k) { return *grains_[k].contact; }
  const contact::GrainContact& grain(std::size_t k) const { return *grains_[k].contact; }
  // Over all grains (0 without one): the contact work (J), the springs' energy (J) and the largest
  // peak penetration (m). With one grain its own figures, bit for bit.
  double contact_work() const;
  double spring_energy() const;
  double peak_penetration() const;
  // The grains' contact states, in order, for a checkpoint.
  std::vector<const contact::GrainContactState*> grain_states() const {
    std::vector<const contact::GrainContactState*> states;
    for (const setup::Grain& g : grains_) states.push_back(&g.contact->contact_state());
    return states;
  }
  // The grains as set up (setup::Grain: geometry and travel figures besides the contact).
  const std::vector<setup::Grain>& grain_setups() const { return grains_; }
  // The first grain as set up, nullptr without a grain.
  const setup::Grain* grain_setup() const { return grains_.empty() ? nullptr : &grains_.front(); }
  const setup::Workpiece& workpiece() const { return workpiece_; }  // its materials moved to the solver
  const std::vector<std::size_t>& probes() const { return probes_; }
  double end_time() const { return end_time_; }
  // The horizontal unit direction along which ft_N is measured (setup::horizontal_travel_direction);
  // the zero vector without a grain.
  const Vec3& travel_direction() const { return travel_direction_; }
  // The first grain's travel along its path at `time` (setup::travel), and at the solver's current
  // time: the travel of forces.csv's totals and of the progress line.
  double travel_at(double time) const { return setup::travel(grain(), time); }
  double travel() const { return travel_at(solver_->time()); }
  // Whether every grain can meet none of the particles [0, count) again
  // (contact::GrainContact::can_meet_no_particle with a clearance of one spacing), or an indentation's
  // unloading has lost contact (contact::GrainContact::released): the cut is over, whatever
  // run.travel or run.end_time asked for. This process's answer: a distributed run asks every
  // process for its owned particles (driver::SolverStepper::grain_has_left).
  bool grain_has_left(std::size_t count) const;
  // The debris check for the particles [0, count) of this process (a distributed run reduces it).
  DebrisFigures debris(std::size_t count) const;
  // The groove's bins at its three stations (driver/groove.hpp) for the particles [0, count) of this
  // process (a distributed run reduces them with a max); empty without a grain.
  std::vector<GrooveBins> groove(std::size_t count) const;
  // The damage on the coarser levels of a graded block for the particles [0, count) (CoarseDamage).
  CoarseDamage coarse_damage(std::size_t count) const;
  // Set by the time loop when it ended the run for that reason.
  void mark_grain_left() { grain_left_ = true; }
  bool grain_left() const { return grain_left_; }

 private:
  setup::Workpiece workpiece_;
  std::vector<setup::Grain> grains_;
  // The solver's external force: the grain itself, or with several the set of them.
  std::optional<contact::GrainSet> grain_set_;
  std::vector<std::size_t> probes_;
  double end_time_;
  Vec3 travel_direction_;
  std::optional<sph::Solver> solver_;  // emplaced once the particles are in place
  bool grain_left_ = false;
  std::size_t particle_count_ = 0;
  int levels_ = 1;
};

}  // namespace scribesph::driver
