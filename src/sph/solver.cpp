#include "sph/solver.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "core/error.hpp"
#include "core/symmetric_eigen.hpp"
#include "sph/kick_work.hpp"
#include "sph/time_step.hpp"
#include "sph/velocity_gradient.hpp"

namespace scribesph::sph {

SolverParameters solver_parameters(const SolverSettings& s, double spacing) {
  SolverParameters p;
  static_cast<SolverSettings&>(p) = s;
  p.spacing = spacing;
  return p;
}

double list_radius(const SolverParameters& parameters) {
  const Kernel kernel(parameters.kernel, parameters.smoothing_factor * parameters.spacing);
  // The same operations as the solver's: kernel_.support_radius() + list_skin_.
  return kernel.support_radius() + parameters.neighbour_skin * kernel.support_radius();
}

double list_radius(const SolverParameters& parameters, std::span<const double> smoothing_lengths) {
  double radius = list_radius(parameters);
  const double h = parameters.smoothing_factor * parameters.spacing;
  for (const double hi : smoothing_lengths) {
    if (!(hi > h)) continue;  // the finest (or not set: the solver's h)
    radius = std::max(radius, list_radius_of(parameters, hi));
  }
  return radius;
}

std::vector<double> list_radii(const SolverParameters& parameters, std::span<const double> smoothing_lengths) {
  const double h = parameters.smoothing_factor * parameters.spacing;
  const bool graded = std::any_of(smoothing_lengths.begin(), smoothing_lengths.end(),
                                  [h](double hi) { return hi != 0.0 && hi != h; });
  std::vector<double> radii;
  if (!graded) return radii;
  radii.reserve(smoothing_lengths.size());
  for (const double hi : smoothing_lengths) radii.push_back(list_radius_of(parameters, hi == 0.0 ? h : hi));
  return radii;
}

Solver::Solver(Particles& particles, std::vector<std::unique_ptr<material::Model>> materials,
               const SolverParameters& parameters, ExternalForce* external, Domain* domain)
    : p_(particles),
      materials_(std::move(materials)),
      parameters_(parameters),
      external_(external),
      domain_(domain),
      kernel_(parameters.kernel, parameters.smoothing_factor * parameters.spacing) {
  list_skin_ = parameters_.neighbour_skin * kernel_.support_radius();
  w_spacing_ = kernel_.value(parameters_.spacing);
  const std::size_t n = p_.size();
  size_scratch();
  if (external_ && domain_) external_->use_domain(domain_);
  kernels_ = pair_kernels(parameters_.simd.value_or(best_simd_isa()));
  for (const auto& m : materials_) {
    speed_limit_.push_back(parameters_.max_speed_factor * m->reference_sound_speed());
    stress_limit_.push_back(m->stress_limit());
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.material[i] >= materials_.size()) throw InputError(fmt::format("particle {} has no material", i));
  }
  use_smoothing_lengths();
}

// A particle set up without a smoothing length takes the solver's h; the block is graded when they
// differ (docs/grading.md), and each particle's list radius is then its own support plus skin.
void Solver::use_smoothing_lengths() {
  const std::size_t n = p_.size();
  p_.smoothing_length.resize(n, 0.0);
  const double h = kernel_.h();
  graded_ = false;
  for (std::size_t i = 0; i < n; ++i) {
    double& hi = p_.smoothing_length[i];
    if (hi == 0.0) hi = h;
    if (!(hi >= h) || !std::isfinite(hi)) {
      throw InputError(fmt::format("particle {}: smoothing length {:.6g} m is below the solver's {:.6g} m (the "
                                   "finest level's: smoothing_factor × spacing)",
                                   i, hi, h));
    }
    if (hi != h) graded_ = true;
  }
  if (domain_) graded_ = domain_->any(graded_);
  update_list_radii();
}

// A graded block's list radius per local particle (owned and halo): its support plus skin, as
// list_radius(parameters, smoothing_lengths) takes them. Empty for one h.
void Solver::update_list_radii() {
  list_radii_.clear();
  if (!graded_) return;
  const std::size_t n = p_.size();
  list_radii_.resize(n);
  for (std::size_t i = 0; i < n; ++i) list_radii_[i] = list_radius_of(parameters_, p_.smoothing_length[i]);
}

void Solver::size_scratch() {
  const std::size_t n = p_.size();
  corrected_stress_.assign(n, PairStress{});
  pair_scalars_.assign(n, PairScalars{});
  stress_power_.assign(n, 0.0);
  artificial_stress_.assign(n, SymTensor3{});
  if (external_) external_force_.assign(n, Vec3{});
  active_.assign(n, 1);
  newly_failed_.assign(n, 0);
  pair_records_.assign(n, PairRecord{});
  fixed_.clear();
  const std::size_t own = owned();
  for (std::size_t i = 0; i < own; ++i)
    if (p_.is_fixed(i)) fixed_.push_back(static_cast<std::uint32_t>(i));
}

void Solver::set_clock(double time, std::uint64_t steps, double dt, double first_dt) {
  time_ = time;
  steps_ = steps;
  dt_ = dt;
  first_dt_ = first_dt;
}

void Solver::rebuild_neighbours_if_needed(bool force) {
  // Only particles still in the sums decide: eroded debris moves freely without forcing a rebuild.
  bool due = force || neighbours_.needs_rebuild(p_.position, p_.flags, flag_eroded, list_skin_);
  if (domain_) due = domain_->any(due);  // every process rebuilds at the same steps
  if (!due) return;
  // A forced build (initialise) keeps the arrangement the Domain was set up with.
  if (domain_ && !force) migrate();
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) active_[i] = p_.is_eroded(i) ? 0 : 1;
  if (domain_) {
    neighbours_.build(p_.position, active_, kernel_.support_radius() + list_skin_, p_.id, owned(), list_radii_);
  } else {
    neighbours_.build(p_.position, active_, kernel_.support_radius() + list_skin_, {}, SIZE_MAX, list_radii_);
  }
  gradient_shape_.resize(neighbours_.total_pairs());
}

// Owned particles go to the process whose cell holds them now, active ones also as halo copies to
// every process within the list radius; every per-particle field travels with them.
void Solver::migrate() {
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) active_[i] = p_.is_eroded(i) ? 0 : 1;
  std::vector<std::uint32_t> work(domain_->owned());
  for (std::size_t i = 0; i < work.size(); ++i) work[i] = static_cast<std::uint32_t>(neighbours_.of(i).size() + 1);
  domain_->plan(p_.position, p_.id, active_, work, list_radii_);
  p_.for_each_field([&](auto& field) { domain_->move(field); });
  if (external_) external_->redistribute(*domain_);
  active_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) active_[i] = p_.is_eroded(i) ? 0 : 1;
  update_list_radii();  // of the new local particles
  domain_->adopt(p_.position, active_, list_radii_);
  size_scratch();
}

// What the two halo updates below send per halo particle and step.
std::size_t Solver::halo_bytes_per_particle_step() {
  const std::size_t kinematics = 2 * sizeof(Vec3) + sizeof(double) + sizeof(std::uint8_t);
  const std::size_t pair_inputs =
      sizeof(std::uint8_t) + 2 * sizeof(double) + sizeof(PairStress) + sizeof(PairScalars) + sizeof(SymTensor3);
  return kinematics + pair_inputs;
}

void Solver::update_halo_kinematics() {
  const FieldRef fields[] = {FieldRef::of(p_.position), FieldRef::of(p_.velocity), FieldRef::of(p_.density),
                             FieldRef::of(p_.flags)};
  domain_->update_halo(fields);
}

void Solver::update_halo_pair_inputs() {
  const FieldRef fields[] = {FieldRef::of(p_.flags),          FieldRef::of(p_.density),
                             FieldRef::of(p_.sound_speed),    FieldRef::of(corrected_stress_),
                             FieldRef::of(pair_scalars_),     FieldRef::of(artificial_stress_)};
  domain_->update_halo(fields);
}

void Solver::initialise() {
  rebuild_neighbours_if_needed(true);
  // Stresses of the current state without advancing it (dt = 0 leaves every model's state as is),
  // then the accelerations of that state.
  const bool fresh = dt_ == 0.0;
  update_rates_and_stress(0.0);
  if (external_) external_->advance_to(time_);
  compute_accelerations(0.0);
  if (fresh) {
    dt_ = stable_dt();
    first_dt_ = dt_;
  }
}

void Solver::kick(double half_dt) {
  const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.is_fixed(i)) continue;
    const Vec3 before = p_.velocity[i];
    p_.velocity[i] += p_.acceleration[i] * half_dt;
    const KickWork w = kick_work(p_.dissipative_acceleration[i], p_.external_acceleration[i], before,
                                 p_.velocity[i], half_dt);
    p_.specific_internal_energy[i] += w.heat;
    p_.external_work[i] += p_.mass[i] * w.external;
  }
  // The supports hold the fixed particles: their reaction cancels the force those receive. Summed
  // over the fixed particles alone, in index order (the same for any number of threads).
  Vec3 reaction;
  for (const std::uint32_t i : fixed_) {
    if (!p_.is_eroded(i)) reaction -= p_.acceleration[i] * (p_.mass[i] * half_dt);
  }
  reaction_impulse_ += reaction;
}

void Solver::step() {
  const double dt = dt_;
  kick(0.5 * dt);
  const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) p_.position[i] += p_.velocity[i] * dt;
  time_ += dt;
  if (external_) external_->advance_to(time_);
  if (domain_) update_halo_kinematics();
  rebuild_neighbours_if_needed(false);
  update_rates_and_stress(dt);
  compute_accelerations(dt);
  kick(0.5 * dt);
  ++steps_;
  dt_ = stable_dt();
}

void Solver::advance_prescribed(double dt) {
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) p_.position[i] += p_.velocity[i] * dt;
  time_ += dt;
  rebuild_neighbours_if_needed(false);
  update_rates_and_stress(dt);
  ++steps_;
}

// The neighbour-loop inputs of both stages.
PairData Solver::pair_data() const {
  PairData d;
  d.record = pair_records_.data();
  d.stress = corrected_stress_.data();
  d.scalars = pair_scalars_.data();
  d.artificial_stress = &artificial_stress_.data()->xx;
  d.wendland = kernel_.kind() == KernelKind::wendland_c2;
  d.h = kernel_.h();
  d.inv_h = 1.0 / kernel_.h();
  d.support2 = kernel_.support_radius() * kernel_.support_radius();
  d.kernel_norm = kernel_.value(0.0);  // W(0) is the normalisation for both kernels
  d.inv_w_spacing = 1.0 / w_spacing_;
  d.eta2 = 0.01 * d.h * d.h;
  d.alpha = parameters_.viscosity_alpha;
  d.beta = parameters_.viscosity_beta;
  d.artificial_stress_on = parameters_.artificial_stress > 0.0;
  if (graded_) d.smoothing_length = p_.smoothing_length.data();
  return d;
}

// What the gradient sums read of each neighbour: the state at the start of the stage (the tensile
// bit and the volume after the density update follow after the sweep, for stage 4).
void Solver::record_gradient_inputs() {
  const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = p_.position[i], v = p_.velocity[i];
    pair_records_[i] = {x.x, x.y, x.z, p_.mass[i] / p_.density[i], v.x, v.y, v.z,
                        p_.is_eroded(i) ? std::int64_t{pair_eroded} : std::int64_t{0}};
  }
}

void Solver::update_rates_and_stress(double dt) {
  const std::size_t n = owned();
  record_gradient_inputs();
  const double eps = parameters_.artificial_stress;
  const bool erode = parameters_.failure == FailureMode::erode;
  const PairData data = pair_data();
  const double f0 = kernel_.gradient_factor(0.0);

#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    newly_failed_[i] = 0;
    if (p_.is_eroded(i)) continue;
    const std::span<const std::uint32_t> list = neighbours_.of(i);
    GradientSums sums;
    kernels_.gradient(data, {i, list.data(), list.size(), gradient_shape_.data() + neighbours_.offset(i)}, sums);
    Mat3 correction;
    const Mat3 l = velocity_gradient_from_sums(sums, f0, &correction);

    // Continuity, integrated exactly over the step for a constant velocity gradient.
    const double trace_l = l(0, 0) + l(1, 1) + l(2, 2);
    // Failed material kept as a fluid carries no tension: once its pressure has fallen to zero it
    // separates (into fragments) instead of stretching, so from then on its density does not fall.
    // It still expands while it has a pressure (a bulking pressure pushes it apart until P = 0).
    // Unheld, separating failed particles lose density, their volume m/rho grows and weighs ever
    // more in their neighbours' sums: a run-away to infinite velocities. Holding the density at rho0
    // instead would let a bulking pressure push for ever without expanding: energy from nowhere.
    const double expansion = std::exp(-trace_l * dt);
    const bool hold = !erode && p_.state[i].failed && p_.state[i].pressure <= 0.0 && expansion < 1.0;
    if (!hold) p_.density[i] *= expansion;

    material::PointIncrement inc;
    inc.rate_of_deformation = symmetric_part(l);
    inc.spin = antisymmetric_part(l);
    inc.dt = dt;
    inc.density = p_.density[i];
    material::PointState& st = p_.state[i];
    const bool was_failed = st.failed;
    const SymTensor3 sigma_old = st.stress();
    const material::PointUpdate up = materials_[p_.material[i]]->update(st, inc);
    p_.sound_speed[i] = up.sound_speed;
    if (st.failed && !was_failed && erode) newly_failed_[i] = 1;

    const SymTensor3 sigma = st.stress();
    const double rho = p_.density[i];
    const Mat3 c = to_mat3(sigma) * correction;
    corrected_stress_[i] = {{c(0, 0), c(0, 1), c(0, 2), c(1, 0), c(1, 1), c(1, 2), c(2, 0), c(2, 1)}};
    pair_scalars_[i].a22 = c(2, 2);
    // Stress power per unit mass, σ:d/ρ, the work-conjugate of the corrected momentum equation, with
    // the mean stress of the step (trapezoidal: exact work of a linear path).
    stress_power_[i] = 0.5 * ddot(sigma_old + sigma, inc.rate_of_deformation) / rho;

    // Gray-Monaghan artificial stress: −ε σ'_a/ρ² on tensile principal stresses σ'_a.
    SymTensor3 rs{};
    if (eps > 0.0) {
      // The positive part of σ (its tensile principal stresses), only where there can be one.
      if (may_have_positive_eigenvalue(sigma)) rs = positive_part(sigma) * (-eps / (rho * rho));
    }
    artificial_stress_[i] = rs;
  }
  apply_erosion_and_record_pair_inputs();
}

// Newly failed particles leave the interactions: the eroded flag, no stress.
void Solver::erode_newly_failed(std::size_t count) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < count; ++i) {
    if (newly_failed_[i]) {
      p_.flags[i] |= flag_eroded;
      corrected_stress_[i] = PairStress{};
      pair_scalars_[i].a22 = 0.0;
      artificial_stress_[i] = SymTensor3{};
    }
  }
}

// Erosion is applied after the sweep so that no particle changed state while others read it. With a
// Domain the owned particles' erosion comes first, then the halo copies get what stage 4 reads
// (the loop below then finds nothing newly failed left to erode: it is idempotent).
void Solver::apply_erosion_and_record_pair_inputs() {
  const std::size_t n = p_.size();
  if (domain_) {
    erode_newly_failed(owned());
    update_halo_pair_inputs();
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (newly_failed_[i]) {
      p_.flags[i] |= flag_eroded;
      corrected_stress_[i] = PairStress{};
      pair_scalars_[i].a22 = 0.0;
      artificial_stress_[i] = SymTensor3{};
    }
    const SymTensor3& r = artificial_stress_[i];  // R_i != 0: some principal stress tensile
    const bool tensile = r.xx != 0.0 || r.yy != 0.0 || r.zz != 0.0;
    pair_records_[i].volume = p_.mass[i] / p_.density[i];
    pair_scalars_[i].mass = p_.mass[i];
    pair_scalars_[i].density = p_.density[i];
    pair_scalars_[i].sound_speed = p_.sound_speed[i];
    pair_records_[i].flags = (p_.is_eroded(i) ? std::int64_t{pair_eroded} : std::int64_t{0}) |
                             (tensile ? std::int64_t{pair_tensile} : std::int64_t{0});
  }
}

void Solver::compute_accelerations(double dt) {
  const std::size_t n = owned();
  if (external_) {
    const std::size_t local = external_force_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < local; ++i) external_force_[i] = Vec3{};
    external_->evaluate(p_, time_, dt, external_force_);
  }
  // ∇_i W_ij = F(0) φ_ij r_ij with φ_ij cached by stage 3; F(0) is applied to the sums.
  const double f0 = kernel_.gradient_factor(0.0);
  const PairData data = pair_data();
  float* const shapes = gradient_shape_.data();

#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.is_eroded(i)) {
      p_.acceleration[i] = p_.dissipative_acceleration[i] = p_.external_acceleration[i] = Vec3{};  // ballistic
      continue;
    }
    const std::span<const std::uint32_t> list = neighbours_.of(i);
    ForceSums s;
    kernels_.force(data, {i, list.data(), list.size(), shapes + neighbours_.offset(i)}, s);
    // Stress term split as σ_i M_i⁻¹ Σ_j V_j φ r + Σ_j σ_j M_j⁻¹ V_j φ r (the first factor is the
    // same for every j); dissipative terms Σ_j m_j T_ij φ r; all times F(0).
    const Vec3 sum_vg{s.volume_gradient[0], s.volume_gradient[1], s.volume_gradient[2]};
    const Vec3 sum_ag{s.stress_gradient[0], s.stress_gradient[1], s.stress_gradient[2]};
    const Vec3 sum_tg{s.dissipative[0], s.dissipative[1], s.dissipative[2]};
    const double* const a = corrected_stress_[i].a;
    const Mat3 own{{{{a[0], a[1], a[2]}, {a[3], a[4], a[5]}, {a[6], a[7], pair_scalars_[i].a22}}}};
    const Vec3 dissipative = sum_tg * f0;
    const Vec3 external = external_ ? external_force_[i] * (1.0 / p_.mass[i]) : Vec3{};
    p_.acceleration[i] = (own * sum_vg + sum_ag) * (f0 / p_.density[i]) + dissipative + external;
    p_.dissipative_acceleration[i] = dissipative;
    p_.external_acceleration[i] = external;
    // The dissipative terms' heat is their work on the kicks (Solver::kick), not credited here.
    p_.specific_internal_energy[i] += stress_power_[i] * dt;
  }
}

double Solver::stable_dt() const {
  const std::size_t n = owned();
  const double* const h = p_.smoothing_length.data();
  double dt_min = std::numeric_limits<double>::infinity();
#pragma omp parallel for reduction(min : dt_min) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.is_eroded(i)) continue;
    dt_min = std::min(dt_min, particle_time_step(h[i], p_.sound_speed[i], norm(p_.velocity[i])));
  }
  // The external force (the grain's penalty springs) may allow less than the CFL step
  // (docs/stability.md).
  const double external_dt = external_ ? external_->stable_dt(p_) : std::numeric_limits<double>::infinity();
  // The minimum over processes of each one's minimum: exact, so the same as the serial minimum.
  const double dt = stable_time_step(parameters_.cfl, dt_min, external_dt);
  return domain_ ? domain_->min(dt) : dt;
}

EnergyMomentum energy_momentum(const Particles& p, std::size_t count) {
  EnergyMomentum e;
  for (std::size_t i = 0; i < count; ++i) {
    const double m = p.mass[i];
    const double k = 0.5 * m * norm2(p.velocity[i]), u = m * p.specific_internal_energy[i];
    (p.is_eroded(i) ? e.eroded_kinetic : e.kinetic) += k;
    (p.is_eroded(i) ? e.eroded_internal : e.internal) += u;
    e.external_work += p.external_work[i];
    e.momentum += p.velocity[i] * m;
  }
  return e;
}

EnergyMomentum Solver::energy_momentum() const { return sph::energy_momentum(p_, owned()); }

double Solver::elastic_energy() const {
  double u = 0.0;
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.is_eroded(i)) continue;
    const material::Model& m = *materials_[p_.material[i]];
    const material::PointState& s = p_.state[i];
    const double v = p_.mass[i] / p_.density[i];
    u += v * (ddot(s.deviatoric_stress, s.deviatoric_stress) / (4.0 * m.shear_modulus()) +
              s.pressure * s.pressure / (2.0 * m.bulk_modulus()));
  }
  return u;
}

std::optional<BlowUp> Solver::check_health() const {
  if (std::optional<BlowUp> bad = first_particle_problem()) return bad;
  return time_step_problem();
}

std::optional<BlowUp> Solver::first_particle_problem() const {
  // The first offender in index order: found in parallel (the lowest index with a problem), then
  // described.
  const std::size_t n = owned();
  std::size_t first = n;
#pragma omp parallel for reduction(min : first) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (i < first && particle_problem(i)) first = i;
  }
  if (first < n) return particle_problem(first);
  return std::nullopt;
}

std::optional<BlowUp> Solver::time_step_problem() const {
  if (first_dt_ > 0.0 && dt_ < parameters_.min_dt_fraction * first_dt_) {
    return BlowUp{fmt::format("time step collapsed to {:.4g} s (first step {:.4g} s)", dt_, first_dt_), 0};
  }
  return std::nullopt;
}

// What is wrong with particle i, if anything (the message is formatted only then).
std::optional<BlowUp> Solver::particle_problem(std::size_t i) const {
  const double limit = speed_limit_[p_.material[i]], stress_limit = stress_limit_[p_.material[i]];
  const Health health = particle_health(p_.position[i], p_.velocity[i], p_.is_eroded(i), p_.state[i].stress(),
                                        p_.density[i], limit, stress_limit);
  switch (health) {
    case Health::ok: return std::nullopt;
    case Health::position: return BlowUp{"non-finite position", i};
    case Health::velocity: return BlowUp{"non-finite velocity", i};
    case Health::stress: return BlowUp{"non-finite stress", i};
    case Health::density: return BlowUp{fmt::format("density {:.4g} kg/m^3", p_.density[i]), i};
    case Health::speed:
      return BlowUp{fmt::format("speed {:.4g} m/s above the limit {:.4g} m/s", norm(p_.velocity[i]), limit), i};
    case Health::range:
      return BlowUp{fmt::format("von Mises stress {:.4g} GPa beyond the material's range ({:.4g} GPa, {})",
                                von_mises(p_.state[i].stress()) * 1e-9, stress_limit * 1e-9,
                                materials_[p_.material[i]]->stress_limit_note()),
                    i};
  }
  return std::nullopt;
}

namespace {
// The Particles fields and the solver's per-particle scratch (corrected_stress_ ... pair_records_,
// active_ and newly_failed_).
std::size_t bytes_per_particle(bool external) {
  const std::size_t per_particle_fields =
      5 * sizeof(Vec3) + 3 * sizeof(double) + sizeof(std::uint16_t) + sizeof(material::PointState) +
      3 * sizeof(double) + sizeof(std::uint32_t) + 2 * sizeof(std::uint8_t);
  const std::size_t scratch = sizeof(double) + sizeof(PairStress) + sizeof(PairScalars) + sizeof(SymTensor3) +
                              (external ? sizeof(Vec3) : 0) + 2 + sizeof(PairRecord);
  return per_particle_fields + scratch;
}
}  // namespace

std::size_t Solver::memory_bytes() const {
  return p_.size() * bytes_per_particle(external_ != nullptr) + neighbours_.memory_bytes() +
         gradient_shape_.capacity() * sizeof(float);
}

std::size_t Solver::planned_memory_bytes(std::size_t particles, std::size_t pairs, bool external) {
  return particles * bytes_per_particle(external) + NeighbourList::planned_memory_bytes(particles, pairs) +
         pairs * sizeof(float);
}

SolverCheckpoint Solver::checkpoint() const {
  SolverCheckpoint c;
  c.time = time_;
  c.steps = steps_;
  c.dt = dt_;
  c.first_dt = first_dt_;
  c.reaction_impulse = reaction_impulse_;
  const std::span<const Vec3> built = neighbours_.built_positions();
  c.neighbour_build_positions.assign(built.begin(), built.end());
  c.neighbour_build_active = active_;  // rebuild_neighbours_if_needed sets it only at a build
  c.neighbour_builds = neighbours_.builds();
  return c;
}

void Solver::restore(const SolverCheckpoint& saved) {
  const std::size_t n = p_.size();
  if (saved.neighbour_build_positions.size() != n || saved.neighbour_build_active.size() != n) {
    throw InputError(fmt::format("checkpoint: the neighbour-list reference holds {} particles, the model {}",
                                 saved.neighbour_build_positions.size(), n));
  }
  set_clock(saved.time, saved.steps, saved.dt, saved.first_dt);
  // A distributed run's processes go on adding their supports' reactions to the one restored sum.
  reaction_impulse_ = !domain_ || domain_->leads() ? saved.reaction_impulse : Vec3{};
  active_ = saved.neighbour_build_active;
  if (domain_) {
    neighbours_.restore(saved.neighbour_build_positions, active_, kernel_.support_radius() + list_skin_,
                        saved.neighbour_builds, p_.id, owned(), list_radii_);
  } else {
    neighbours_.restore(saved.neighbour_build_positions, active_, kernel_.support_radius() + list_skin_,
                        saved.neighbour_builds, {}, SIZE_MAX, list_radii_);
  }
  // The per-entry kernel-gradient cache follows the lists (filled by the next step's stage 3).
  gradient_shape_.resize(neighbours_.total_pairs());
  if (external_) external_->advance_to(time_);
}

}  // namespace scribesph::sph
