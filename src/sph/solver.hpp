#pragma once
// Updated-Lagrangian SPH for solids, explicit in time.
//
// Per step (kick-drift-kick leapfrog):
//   1. kick     v ← v + ½dt a                         (free particles; fixed ones stay at rest)
//   2. drift    x ← x + dt v;  the external force source advances to t + dt
//   3. rates    L_i = [Σ_j V_j (v_j − v_i) ⊗ ∇W_ij] M_i⁻¹,  M_i = Σ_j V_j (x_j − x_i) ⊗ ∇W_ij
//               (Randles & Libersky 1996 normalisation: exact for linear velocity fields; M_i⁻¹
//               with M_i's eigenvalues floored at 0.1 where its neighbours do not span 3D,
//               sph/velocity_gradient.hpp)
//               ρ_i ← ρ_i exp(−tr(L_i) dt)            (continuity, integrated exactly for constant L;
//               failure = fluid: a failed particle whose pressure has fallen to zero keeps its ρ_i
//               where it would fall, since failed material carries no tension and separates
//               instead of stretching)
//               material update with d = sym L, w = skew L (Jaumann rate inside the model)
//   4. forces   dv_i/dt = Σ_j [m_j/(ρ_i ρ_j)] (σ_i M_i⁻¹ + σ_j M_j⁻¹) · ∇_i W_ij
//                         + Σ_j m_j (−Π_ij I + f_ij⁴ (R_i + R_j)) · ∇_i W_ij + F_ext/m_i
//               The stress term is the variational counterpart of the corrected gradient (Bonet &
//               Lok 1999): its power equals −Σ V_i σ_i : L_i exactly, so the stress power σ:d/ρ is
//               the internal energy that balances the kinetic energy, surfaces included.
//               Π_ij: Monaghan artificial viscosity; R: Gray, Monaghan & Swift (2001) artificial
//               stress against the tensile instability. Every pair term is symmetric in i, j and ∇W
//               is antisymmetric, so linear momentum is conserved to round-off.
//               du_i/dt = σ_i:d_i/ρ_i − ½ Σ_j m_j v_ij · T_ij · ∇_i W_ij  (T: the dissipative terms)
//   5. kick     v ← v + ½dt a
//   6. dt       cfl · min_i h / (c_i + |v_i|)
// Every sum over neighbours is a gather in a fixed order, so results are bit-for-bit the same for any
// number of threads; and, with a Domain (sph/domain.hpp, docs/mpi.md), for any number of processes:
// each process advances its owned particles, the halo copies are refreshed after the drift (what
// stage 3 reads) and after stage 3 (what stage 4 reads), particles migrate at list rebuilds, and the
// rebuild test and the time step are reduced exactly over all processes.
#include <cstdint>
#include <memory>
#include <span>
#include <optional>
#include <string>
#include <vector>

#include "material/model.hpp"
#include "sph/particle_health.hpp"
#include "sph/domain.hpp"
#include "sph/external_force.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbour_list.hpp"
#include "sph/pair_sums.hpp"
#include "sph/particles.hpp"
#include "sph/settings.hpp"

namespace scribesph::sph {


// The solver's parameters of a case: its [solver] settings on the workpiece's spacing.
SolverParameters solver_parameters(const SolverSettings& settings, double spacing);

// The neighbour lists' radius, kernel support + skin: the depth of a domain's halo (docs/mpi.md).
double list_radius(const SolverParameters& parameters);
// The largest list radius of particles with these smoothing lengths (a graded block's coarsest
// level: the halo depth that holds every pair, docs/grading.md); list_radius(parameters) for one h.
double list_radius(const SolverParameters& parameters, std::span<const double> smoothing_lengths);
// Each particle's list radius (an h of 0 is the solver's h), as the solver's lists take them; empty
// when every particle has the solver's h (one radius, list_radius(parameters)).
std::vector<double> list_radii(const SolverParameters& parameters, std::span<const double> smoothing_lengths);

// The energies of the particles still in the model and, apart, of the eroded ones (they keep flying
// with the energy they left with: what erosion carried out of the model); the momentum of all.
struct EnergyMomentum {
  double kinetic = 0.0;           // J, particles not eroded
  double internal = 0.0;          // J, accumulated stress power including dissipation, particles not eroded
  double eroded_kinetic = 0.0;    // J, eroded particles
  double eroded_internal = 0.0;   // J, eroded particles
  double external_work = 0.0;     // J, done by the external force (the grain) on every particle
  Vec3 momentum;                  // kg m/s, every particle

  double total_kinetic() const { return kinetic + eroded_kinetic; }
  double total_internal() const { return internal + eroded_internal; }
};

// The energies and momentum of `particles` (of the first `count`), summed in index order.
EnergyMomentum energy_momentum(const Particles& particles, std::size_t count);

// A particle that made the run stop, for the diagnostic.
struct BlowUp {
  std::string quantity;  // "NaN velocity", "speed 1.2e5 m/s above limit 1.2e4 m/s", ...
  std::size_t particle = 0;
};

// Everything of the solver's own state that a restart needs besides the particles, so that the
// continued run is bit-for-bit the run that was never stopped: the clock, the supports' impulse, and
// the neighbour lists' reference (the positions and active mask of their last build; rebuilding from
// these reproduces the lists, their order and every later rebuild decision). The per-step scratch is
// not in it: every stage recomputes it before use.
struct SolverCheckpoint {
  double time = 0.0;
  std::uint64_t steps = 0;
  double dt = 0.0;
  double first_dt = 0.0;
  Vec3 reaction_impulse;
  std::vector<Vec3> neighbour_build_positions;
  std::vector<std::uint8_t> neighbour_build_active;
  std::uint64_t neighbour_builds = 0;

  friend bool operator==(const SolverCheckpoint&, const SolverCheckpoint&) = default;
};

class Solver {
 public:
  // With `domain`, `particles` is this process's share (sph/domain.hpp) and every stage acts on
  // the owned particles; checkpoint() is then the process's share, which the driver gathers into
  // a serial checkpoint, and restore() takes the share of one (docs/mpi.md, Checkpoints).
  Solver(Particles& particles, std::vector<std::unique_ptr<material::Model>> materials,
         const SolverParameters& parameters, ExternalForce* external = nullptr, Domain* domain = nullptr);

  // Builds the neighbour lists, evaluates the initial stresses and accelerations and the first dt.
  // Called once before the first step (and again after a restart has loaded a state).
  void initialise();
  // Advances one step of the current dt.
  void step();
  // Verification with prescribed motion: moves the particles with their current velocities for dt and
  // updates densities and stresses from the resulting velocity gradients, without the momentum
  // equation (velocities stay as the caller set them).
  void advance_prescribed(double dt);

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  double dt() const { return dt_; }
  const Kernel& kernel() const { return kernel_; }
  // A graded block: the particles' smoothing lengths differ (docs/grading.md).
  bool graded() const { return graded_; }
  const SolverParameters& parameters() const { return parameters_; }
  const material::Model& material(std::size_t id) const { return *materials_[id]; }
  std::size_t material_count() const { return materials_.size(); }
  // The blow-up check's speed limit for material `id`, max_speed_factor · c0 (sph/particle_health.hpp).
  double speed_limit(std::size_t id) const { return speed_limit_[id]; }
  // Its stress limit for material `id`, the material's range (material::Model::stress_limit).
  double stress_limit(std::size_t id) const { return stress_limit_[id]; }
  const NeighbourList& neighbours() const { return neighbours_; }
  SimdIsa simd_isa() const { return kernels_.isa; }

  // Of the owned particles (all of them without a Domain).
  EnergyMomentum energy_momentum() const;
  // Stored elastic energy Σ V_i (s:s/(4G) + P²/(2K)) with the small-strain moduli of each material:
  // for verification of elastic problems (not part of the outputs).
  double elastic_energy() const;
  // Impulse delivered by the supports of the fixed particles since the start, N s.
  Vec3 fixed_reaction_impulse() const { return reaction_impulse_; }
  // Checks for NaN/Inf and runaway particles; returns the first offender (of the owned particles).
  std::optional<BlowUp> check_health() const;
  // Its two parts: the first particle with a problem, a time step that collapsed.
  std::optional<BlowUp> first_particle_problem() const;
  std::optional<BlowUp> time_step_problem() const;
  // Approximate bytes held per particle by the particles, the solver's scratch and the lists.
  std::size_t memory_bytes() const;
  // What memory_bytes() counts for `particles` particles and `pairs` neighbour-list entries, before
  // any is built: the run's memory check (driver/model_memory) estimates a model with it.
  static std::size_t planned_memory_bytes(std::size_t particles, std::size_t pairs, bool external);

  // For restarts: set the clock and step size of a loaded state before initialise().
  void set_clock(double time, std::uint64_t steps, double dt, double first_dt);
  double first_dt() const { return first_dt_; }

  // Checkpoint and restart. checkpoint() after initialise() or any step; restore() instead of
  // initialise() on a solver whose particles were loaded from the same checkpoint: the accelerations
  // and sound speeds come from the particles as saved, nothing is re-evaluated, so the next step is
  // the one the original run would have taken. The external force (the grain) restores its own state.
  SolverCheckpoint checkpoint() const;
  // Bytes a distributed run's two halo updates send per halo particle and step (docs/mpi.md).
  static std::size_t halo_bytes_per_particle_step();
  void restore(const SolverCheckpoint& saved);

 private:
  void rebuild_neighbours_if_needed(bool force);
  void use_smoothing_lengths();
  void update_list_radii();
  // The particles this process advances: all of them without a Domain.
  std::size_t owned() const { return domain_ ? domain_->owned() : p_.size(); }
  void size_scratch();   // the per-particle scratch for the current particles
  void migrate();        // a Domain's migration at a rebuild
  void erode_newly_failed(std::size_t count);  // stage 3, after the sweep
  void update_halo_kinematics();               // what stage 3 reads of the halo copies
  void update_halo_pair_inputs();              // what stage 4 reads of them
  PairData pair_data() const;
  void update_rates_and_stress(double dt);  // stage 3
  void record_gradient_inputs();             // stage 3, before the sweep: what the gradient sums read
  void apply_erosion_and_record_pair_inputs();  // stage 3, after the sweep: what stage 4 reads
  void compute_accelerations(double dt);    // stage 4
  void kick(double half_dt);
  std::optional<BlowUp> particle_problem(std::size_t i) const;
  double stable_dt() const;

  Particles& p_;
  std::vector<std::unique_ptr<material::Model>> materials_;
  SolverParameters parameters_;
  ExternalForce* external_;
  Domain* domain_;
  Kernel kernel_;
  NeighbourList neighbours_;
  double list_skin_ = 0.0;
  double w_spacing_ = 0.0;  // W(Δp), for the artificial-stress factor
  // A graded block (docs/grading.md): the particles' smoothing lengths differ, and every pair takes
  // h_ij = (h_i + h_j)/2; list_radii_ holds each particle's list radius 2 h_i (1 + skin).
  bool graded_ = false;
  std::vector<double> list_radii_;

  // Scratch per particle, allocated once.
  std::vector<PairStress> corrected_stress_;    // σ_i M_i⁻¹ without its (2, 2) component,
  std::vector<PairScalars> pair_scalars_;       // which is here, with m_i, ρ_i, c_i
  std::vector<double> stress_power_;            // σ_i:d_i/ρ_i, W/kg
  std::vector<SymTensor3> artificial_stress_;   // R_i
  std::vector<PairRecord> pair_records_;        // what the pair loops read of each particle
  PairKernels kernels_;
  std::vector<std::uint32_t> fixed_;            // the fixed particles, in index order
  std::vector<double> speed_limit_;             // per material: max_speed_factor · c0, m/s
  std::vector<double> stress_limit_;            // per material: its range (Model::stress_limit), Pa
  std::vector<Vec3> external_force_;            // N (only with an external force)
  std::vector<std::uint8_t> active_;            // not eroded at the last neighbour-list build
  std::vector<std::uint8_t> newly_failed_;
  std::vector<float> gradient_shape_;           // per list entry: φ_ij of ∇W, from stage 3 for stage 4

  double time_ = 0.0;
  double dt_ = 0.0;
  double first_dt_ = 0.0;
  std::uint64_t steps_ = 0;
  Vec3 reaction_impulse_;
};

}  // namespace scribesph::sph
