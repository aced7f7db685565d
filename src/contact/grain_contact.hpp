#pragma once
// The diamond grain as an external force on the workpiece: a rigid surface (contact/rigid_surface)
// that translates along its path (contact/grain_path: straight, indentation or the wheel's arc),
// pressing on the particles through the penalty law with Coulomb friction (contact/penalty), one
// contact point per particle (its centre).
//
// Per force evaluation at time t (solver stage 4), with v = v(t) the path's velocity then:
//   - the grain's reference point is at r(t), the path's position (setup/grain.hpp builds the
//     path);
//   - every active (not eroded) particle within reach of the surface gets
//     F_i = penalty_contact(delta_i, n_i, v_i - v, dt, H_i) from its penetration delta_i = -signed
//     distance of its centre, the outward normal there, its velocity minus the grain's and its stored
//     tangential traction H_i, which is replaced by the new one (parallel over particles, each
//     writing only its own entries);
//   - the force on the grain is F = -sum_i F_i, summed serially in double precision in particle order
//     after the parallel loop, so it is the same bit for bit for any thread count and exactly
//     balances what the particles receive (fixed particles included: their share goes to the
//     supports' reaction, Solver::fixed_reaction_impulse);
//   - the contact work, the work done by the grain on the workpiece, W = integral of -F . v dt, grows
//     by -(F_prev . v_prev + F . v) (t - t_prev) / 2: the trapezoidal rule over the step with the
//     force and the velocity of each evaluation (v_prev = v(t_prev)), which for a constant velocity is
//     exactly the impulse the leapfrog's two half kicks deliver, so W = -v . (impulse of F) to
//     round-off. It is computed as -[(F_prev + F) . (v_prev + v)/2 + (F_prev - F) . (v_prev - v)/2]
//     (t - t_prev) / 2, the same sum, whose second term is left out when v_prev = v, so that a
//     straight path adds the same bits as a constant-velocity grain always did;
//   - the interface work, what the grain did on the interface rather than on the particles, is W less
//     the work the particles received through the kicks (the solver counts it exactly, per particle:
//     sph/kick_work.hpp). What the interface holds of it is the springs' energy; the rest it
//     dissipated: friction heat = W - received - spring energy (Coulomb slip, damping if any, and the
//     springs' energy dropped when a contact opens).
// The contact state (the per-particle tangential tractions and forces of the last evaluation, the
// work, the last force and time, the diagnostics) is one value, GrainContactState, for checkpoints.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "contact/grain_path.hpp"
#include "contact/particle_contact.hpp"
#include "contact/penalty.hpp"
#include "contact/rigid_surface.hpp"
#include "core/vec3.hpp"
#include "sph/external_force.hpp"

namespace scribesph::contact {

// omega dt for the contact's time-step limit, GrainContact::stable_dt. The stability study
// (bench/stability_study.cpp, docs/stability.md) measured the scheme unstable above omega dt = 1.67
// (1.67-1.76 for 4, 16 and 64 times the default stiffness), omega = sqrt(k/m) of a particle on the
// penalty spring: below the limit 2 of an isolated spring under the leapfrog, since the particle is
// also held by its neighbours. This is that limit times the safety margin 0.8 of the default CFL.
inline constexpr double contact_omega_dt = 0.8 * 1.67;

struct GrainContactState {
  std::vector<Vec3> tangential_history;  // per particle, N (zero out of contact)
  std::vector<Vec3> particle_force;      // per particle, force on it at the last evaluation, N
  double contact_work = 0.0;             // J, work done by the grain on the workpiece since t = 0
  Vec3 force_on_grain;                   // of the last evaluation, N
  double last_time = 0.0;                // s, time of the last evaluation
  std::size_t contacts = 0;              // particles in contact at the last evaluation
  double max_penetration = 0.0;          // m, at the last evaluation
  double spring_energy = 0.0;            // J, held in the penalty springs at the last evaluation
  double peak_penetration = 0.0;         // m, the largest max_penetration of any evaluation so far
  // An unloading indentation that has lost contact: from then on the grain touches nothing (the load
  // stays zero, no chatter of a particle layer in and out of contact at the turn), and the run ends.
  bool released = false;
};

class GrainContact final : public sph::ExternalForce {
 public:
  // `surface` is in the grain frame; `reference_point` is the grain-frame position of the grain's
  // reference point (geometry::GrainGeometry::reference_point): the world position of a grain-frame
  // point q at time t is q - reference_point + position(t).
  GrainContact(RigidSurface surface, Vec3 reference_point, GrainPath path, PenaltyParameters penalty,
               std::size_t particle_count);

  void advance_to(double time) override;
  // `force` and `particles` must have particle_count entries (std::invalid_argument otherwise).
  void evaluate(const sph::Particles& particles, double time, double dt, std::span<Vec3> force) override;
  // The contact's own time-step limit, contact_omega_dt / omega with omega = sqrt(max(k, k_t) / m_min)
  // for the lightest active particle: the frequency of a particle on the stiffest penalty spring
  // (docs/stability.md). Infinite when every particle is eroded or the springs have no stiffness.
  double stable_dt(const sph::Particles& particles) const override;
  // The same limit for a given lightest active particle's mass (kg).
  double stable_dt_for_mass(double min_mass) const;

  // The bookkeeping of one evaluation at `time` from its sums over the particles (the force on the
  // particles in contact, their springs' energy, the contacts and the largest penetration): the force
  // on the grain, the work, the diagnostics. evaluate() ends with it; the GPU backend (src/gpu/)
  // reduces the sums on the device and calls it.
  void record_evaluation(double time, const Vec3& force_on_particles, double spring_energy, std::size_t contacts,
                         double max_penetration);
  // The per-particle part of the state from the GPU backend (particle_count entries each).
  void load_particle_state(std::span<const Vec3> tangential_history, std::span<const Vec3> particle_force);

  // The reference point's world position at time t (what forces.csv writes as tool_*_m).
  Vec3 position(double time) const { return path_.position(time); }
  // The grain's velocity at time t (the path's).
  Vec3 velocity(double time) const { return path_.velocity(time); }
  // The translation from the grain frame to the world at time t: position(t) - reference_point.
  Vec3 translation(double time) const { return position(time) - reference_point_; }
  const GrainPath& path() const { return path_; }
  const PenaltyParameters& penalty() const { return penalty_; }
  // A graded block (docs/grading.md): penalty() is the fine level's, for particles of smoothing
  // length `fine_h`; a particle of h_i gets k h_i/fine_h (k = κ M s per cell, docs/contact.md), so
  // that its contact frequency sqrt(k/m) goes as 1/s and the fine level keeps setting the step.
  void grade_stiffness(double fine_h) { graded_h_ = fine_h; }
  double graded_h() const { return graded_h_; }  // 0 without grade_stiffness
  const RigidSurface& surface() const { return surface_; }
  Vec3 reference_point() const { return reference_point_; }
  // Force on the grain from the last evaluation, N.
  Vec3 force_on_grain() const { return state_.force_on_grain; }
  double contact_work() const { return state_.contact_work; }
  // Particles in contact at the last evaluation, and the largest penetration then (m).
  std::size_t contacts() const { return state_.contacts; }
  double max_penetration() const { return state_.max_penetration; }
  // The largest penetration of any evaluation since t = 0 (m): how far the penalty springs gave way.
  double peak_penetration() const { return state_.peak_penetration; }
  // Energy stored in the penalty springs at the last evaluation: sum of k delta^2/2 + |F_t|^2/(2 k_t)
  // over the contacts (J). The energy balance of a frictionless run is
  // kinetic + internal + spring_energy = contact work (+ the initial energy).
  double spring_energy() const { return state_.spring_energy; }
  // Energy the interface has dissipated since t = 0 (J), given the work the particles have received
  // from the grain (`received`, J: sph::EnergyMomentum::external_work): the contact work less that
  // less what the springs hold now. Coulomb slip at mu F_n |v_slip| makes all of it with the default
  // undamped springs, so the balance with friction is
  // kinetic + internal + spring_energy + friction_heat = contact work (+ the initial energy).
  double friction_heat(double received) const {
    return state_.contact_work - received - state_.spring_energy;
  }

  // True when none of the particles [0, count) still in the sums can meet the grain again at the
  // current velocities: each lies, along some axis, beyond the grain's bounding box at `time` by more
  // than `clearance` with a velocity along that axis that does not close the gap (a particle at rest
  // behind the grain, debris flying ahead faster than it or away to the side). Eroded particles never
  // touch the grain and do not count. The run ends there (driver/time_loop).
  bool can_meet_no_particle(const sph::Particles& particles, std::size_t count, double time,
                            double clearance) const;
  // The first time from t = 0 at which that holds for the particles held where they are now (at
  // rest): an estimate of where the cut ends, for `scribesph info`. Infinite if never. Closed form on
  // a straight path; on the others the first of 4096 times up to `horizon` (s) where it holds.
  double leaving_time(const sph::Particles& particles, double clearance, double horizon = 0.0) const;
  // True once an indentation's unloading has lost contact: set by the first evaluation during the
  // unloading that finds no particle in contact (record_evaluation) and kept (hysteresis on the
  // contact state, in the checkpoint); the grain then touches nothing and the run ends
  // (driver/time_loop).
  bool released() const { return state_.released; }

  const GrainContactState& contact_state() const { return state_; }
  // Loads a checkpointed state (per-particle arrays of particle_count entries, else
  // std::invalid_argument). The first evaluation after a restore, at the restored time with dt = 0
  // (Solver::initialise), gives back the stored per-particle forces unchanged instead of evaluating
  // the law again (which would turn the stored tractions once more and change their last bits), so a
  // restarted run continues bit for bit.
  void restore(GrainContactState state);

  // Domain decomposition (sph/domain.hpp, docs/mpi.md): evaluate() then acts on the owned particles
  // and sums the contacts of every process in id order, so that every process holds the grain state
  // of the serial run bit for bit; redistribute() moves the per-particle state with a migration.
  void use_domain(const sph::Domain* domain) override { domain_ = domain; }
  void redistribute(const sph::Domain& domain) override;

 private:
  // One particle's share of the totals; they are summed in id order.
  struct Contribution {
    std::uint64_t id = 0;      // first: Domain::all_gather_ordered's key
    Vec3 force;                // on the particle, N
    double energy = 0.0;       // in its spring, J
  };
  // The totals of the evaluation from contributions_ (of every process with a Domain).
  void add_up_contributions(std::size_t contacts, double max_penetration, double time);

  RigidSurface surface_;
  Vec3 reference_point_;
  GrainPath path_;
  PenaltyParameters penalty_;
  double graded_h_ = 0.0;  // > 0: the stiffness per particle follows its h (grade_stiffness)
  double margin_ = 0.0;  // may_contact margin: round-off of the bounding-box test only
  GrainContactState state_;
  std::vector<double> particle_energy_;   // scratch: spring energy per particle
  std::vector<std::uint8_t> in_contact_;  // scratch: 1 for a particle in contact
  bool restored_ = false;
  const sph::Domain* domain_ = nullptr;
  std::vector<Contribution> contributions_, all_contributions_;  // scratch, in id order
  std::vector<std::byte> gathered_;                              // scratch of the gather
};

}  // namespace scribesph::contact
