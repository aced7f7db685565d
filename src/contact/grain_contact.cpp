#include "contact/grain_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace scribesph::contact {
namespace {

// The grain's velocity over the step from the last evaluation to this one, as the contact work's
// trapezoid uses it.
struct GrainStepMotion {
  Vec3 mean_velocity;    // (v_prev + v) / 2, exactly v on a steady path
  Vec3 velocity_change;  // v_prev - v
  bool steady = true;    // v_prev == v: the second trapezoid term is left out (straight paths' bits)
};

GrainStepMotion grain_step_motion(const Vec3& last_velocity, const Vec3& velocity) {
  GrainStepMotion m;
  m.steady = last_velocity == velocity;
  m.mean_velocity = m.steady ? velocity : 0.5 * (last_velocity + velocity);
  m.velocity_change = last_velocity - velocity;
  return m;
}

}  // namespace

GrainContact::GrainContact(RigidSurface surface, Vec3 reference_point, GrainPath path,
                           PenaltyParameters penalty, std::size_t particle_count)
    : surface_(std::move(surface)), reference_point_(reference_point), path_(path), penalty_(penalty) {
  // may_contact is a bounding-box (and sphere) test; a contact needs a negative signed distance, so
  // a margin only has to absorb the round-off of that test.
  const geometry::Box& box = surface_.bounds();
  margin_ = 1e-9 * norm(box.max - box.min);
  state_.tangential_history.assign(particle_count, Vec3{});
  state_.particle_force.assign(particle_count, Vec3{});
  particle_energy_.assign(particle_count, 0.0);
  in_contact_.assign(particle_count, 0);
}

// The grain's path is a closed-form function of time: nothing to advance.
void GrainContact::advance_to(double /*time*/) {}

void GrainContact::evaluate(const sph::Particles& p, double time, double dt, std::span<Vec3> force) {
  const std::size_t n = state_.particle_force.size();
  if (p.size() != n || force.size() != n) {
    throw std::invalid_argument(fmt::format(
        "GrainContact: built for {} particles, evaluated with {} ({} forces)", n, p.size(), force.size()));
  }
  if (restored_) {
    restored_ = false;
    if (dt == 0.0 && time == state_.last_time) {
      for (std::size_t i = 0; i < n; ++i) force[i] += state_.particle_force[i];
      return;
    }
  }

  const Vec3 translation = this->translation(time);
  const Vec3 velocity = path_.velocity(time);
  std::vector<Vec3>& history = state_.tangential_history;
  std::vector<Vec3>& particle_force = state_.particle_force;
  std::size_t contacts = 0;
  double max_penetration = 0.0;
  const std::size_t count = domain_ ? domain_->owned() : n;  // the particles this process evaluates
  const bool released = state_.released;

  // Each particle writes only its own entries; contacts and the maximum are exact reductions.
#pragma omp parallel for schedule(dynamic, 1024) reduction(+ : contacts) reduction(max : max_penetration)
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3 x = p.position[i];
    const bool near = !released && !p.is_eroded(i) && surface_.may_contact(x - translation, margin_);
    const SurfaceQuery q = near ? surface_.query_world(x, translation) : SurfaceQuery{};
    const double penetration = -q.signed_distance;
    const bool touching = near && penetration > 0.0;
    PenaltyParameters k = penalty_;
    if (graded_h_ > 0.0 && p.smoothing_length[i] != graded_h_) {
      const double scale = p.smoothing_length[i] / graded_h_;
      k.normal_stiffness *= scale;
      k.tangential_stiffness *= scale;
    }
    const ParticleContact c = particle_contact(touching, penetration, q.normal, p.velocity[i], velocity, dt, k, history[i]);
    particle_force[i] = c.force;
    particle_energy_[i] = c.spring_energy;
    in_contact_[i] = c.touching ? 1 : 0;
    if (touching) {
      ++contacts;
      max_penetration = std::max(max_penetration, penetration);
    }
  }

  // The contributions in particle order (= id order), summed serially after the parallel loop.
  contributions_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    if (in_contact_[i] == 0) continue;
    contributions_.push_back({p.id[i], particle_force[i], particle_energy_[i]});
    force[i] += particle_force[i];
  }
  add_up_contributions(contacts, max_penetration, time);
}

// Serial, in id order over every process's contacts: the same sums for any number of threads and of
// processes (docs/mpi.md: a few hundred records, gathered every step).
void GrainContact::add_up_contributions(std::size_t contacts, double max_penetration, double time) {
  const std::vector<Contribution>* all = &contributions_;
  if (domain_) {
    domain_->all_gather_ordered(sph::record_bytes(contributions_), sizeof(Contribution), gathered_);
    sph::records_from_bytes(gathered_, all_contributions_);
    all = &all_contributions_;
    contacts = static_cast<std::size_t>(domain_->sum(contacts));
    max_penetration = domain_->max(max_penetration);
  }
  Vec3 sum;
  double energy = 0.0;
  for (const Contribution& c : *all) {
    sum += c.force;
    energy += c.energy;
  }
  record_evaluation(time, sum, energy, contacts, max_penetration);
}

void GrainContact::record_evaluation(double time, const Vec3& force_on_particles, double spring_energy,
                                     std::size_t contacts, double max_penetration) {
  const GrainStepMotion m = grain_step_motion(path_.velocity(state_.last_time), path_.velocity(time));
  const Vec3 on_grain = -force_on_particles;
  // Trapezoidal over the step: the leapfrog applies each evaluation's force for half of the step
  // before and half of the step after it.
  double power = dot(state_.force_on_grain + on_grain, m.mean_velocity);
  if (!m.steady) power += 0.5 * dot(state_.force_on_grain - on_grain, m.velocity_change);
  state_.contact_work -= 0.5 * (time - state_.last_time) * power;
  state_.force_on_grain = on_grain;
  state_.last_time = time;
  state_.contacts = contacts;
  state_.max_penetration = max_penetration;
  state_.peak_penetration = std::max(state_.peak_penetration, max_penetration);
  state_.spring_energy = spring_energy;
  if (!state_.released && contacts == 0 && path_.unloading(time)) state_.released = true;
}

void GrainContact::load_particle_state(std::span<const Vec3> tangential_history, std::span<const Vec3> particle_force) {
  if (tangential_history.size() != state_.tangential_history.size() ||
      particle_force.size() != state_.particle_force.size()) {
    throw std::invalid_argument("GrainContact::load_particle_state: wrong number of particles");
  }
  std::copy(tangential_history.begin(), tangential_history.end(), state_.tangential_history.begin());
  std::copy(particle_force.begin(), particle_force.end(), state_.particle_force.begin());
}

double GrainContact::stable_dt(const sph::Particles& p) const {
  double min_mass = std::numeric_limits<double>::infinity();
  const std::size_t n = p.size();
#pragma omp parallel for reduction(min : min_mass) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_eroded(i)) min_mass = std::min(min_mass, p.mass[i]);
  }
  return stable_dt_for_mass(min_mass);
}

double GrainContact::stable_dt_for_mass(double min_mass) const {
  const double k = std::max(penalty_.normal_stiffness, penalty_.tangential_stiffness);
  if (!(k > 0.0) || !std::isfinite(min_mass)) return std::numeric_limits<double>::infinity();
  return contact_omega_dt * std::sqrt(min_mass / k);
}

void GrainContact::redistribute(const sph::Domain& domain) {
  domain.move(state_.tangential_history);
  domain.move(state_.particle_force);
  const std::size_t n = state_.particle_force.size();
  particle_energy_.assign(n, 0.0);
  in_contact_.assign(n, 0);
}

void GrainContact::restore(GrainContactState state) {
  const std::size_t n = state_.particle_force.size();
  if (state.tangential_history.size() != n || state.particle_force.size() != n) {
    throw std::invalid_argument(
        fmt::format("GrainContact::restore: the state holds {} tractions and {} forces for {} particles",
                    state.tangential_history.size(), state.particle_force.size(), n));
  }
  state_ = std::move(state);
  restored_ = true;
}

namespace {

// The box of the particles still in the sums (eroded ones never touch the grain); empty (lo > hi)
// when every particle is eroded.
struct ParticleBounds {
  Vec3 lo, hi;
  explicit ParticleBounds(const sph::Particles& p) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    lo = {inf, inf, inf};
    hi = {-inf, -inf, -inf};
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.is_eroded(i)) continue;
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p.position[i][k]);
        hi[k] = std::max(hi[k], p.position[i][k]);
      }
    }
  }
  bool empty() const { return !(lo.x <= hi.x); }
};

// Along some axis the grain's box [lo, hi], moving at v, lies beyond the particles' box (at rest) by
// more than `clearance` and does not move back towards it.
bool apart(const Vec3& lo, const Vec3& hi, const Vec3& v, const ParticleBounds& b, double clearance) {
  for (int k = 0; k < 3; ++k) {
    if (lo[k] > b.hi[k] + clearance && v[k] >= 0.0) return true;
    if (hi[k] < b.lo[k] - clearance && v[k] <= 0.0) return true;
  }
  return false;
}

}  // namespace

bool GrainContact::can_meet_no_particle(const sph::Particles& p, std::size_t count, double time,
                                        double clearance) const {
  const Vec3 t = translation(time);
  const Vec3 lo = surface_.bounds().min + t, hi = surface_.bounds().max + t;
  const Vec3 v = path_.velocity(time);
  auto clear = [&](std::size_t i) {
    const Vec3& x = p.position[i];
    const Vec3& u = p.velocity[i];
    for (int k = 0; k < 3; ++k) {
      if (x[k] > hi[k] + clearance && u[k] >= v[k]) return true;
      if (x[k] < lo[k] - clearance && u[k] <= v[k]) return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < count; ++i) {
    if (!p.is_eroded(i) && !clear(i)) return false;
  }
  return true;
}

double GrainContact::leaving_time(const sph::Particles& p, double clearance, double horizon) const {
  const ParticleBounds b(p);
  if (b.empty()) return 0.0;
  if (!path_.constant_velocity()) {
    // The particles at rest: clear once the grain's box is beyond theirs by `clearance` along an
    // axis and it does not move back along it.
    auto clear = [&](double time) {
      const Vec3 t = translation(time);
      return apart(surface_.bounds().min + t, surface_.bounds().max + t, path_.velocity(time), b, clearance);
    };
    constexpr int samples = 4096;
    if (!(horizon > 0.0 && std::isfinite(horizon))) return std::numeric_limits<double>::infinity();
    for (int s = 0; s <= samples; ++s) {
      if (clear(horizon * s / samples)) return horizon * s / samples;
    }
    return std::numeric_limits<double>::infinity();
  }
  const Vec3 t0 = translation(0.0);
  const Vec3 grain_lo = surface_.bounds().min + t0, grain_hi = surface_.bounds().max + t0;
  const Vec3 v = path_.velocity(0.0);
  double earliest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (v[k] > 0.0) earliest = std::min(earliest, std::max(0.0, (b.hi[k] + clearance - grain_lo[k]) / v[k]));
    if (v[k] < 0.0) earliest = std::min(earliest, std::max(0.0, (b.lo[k] - clearance - grain_hi[k]) / v[k]));
  }
  return earliest;
}

}  // namespace scribesph::contact
