#pragma once
// One particle's response to the grain at one force evaluation: the contact law of
// contact/grain_contact.hpp for a single particle, written once (SCRIBESPH_HD) for the CPU solver's
// GrainContact::evaluate and the GPU backend's grain stage (gpu/backend.hpp), so that both do the
// same operations in the same order and `--device gpu-on-host` gives the CPU's bytes.
//
// Given whether the particle touches the grain (its centre inside, penetration delta > 0, outward
// normal n there), its velocity v_i, the force F_prev it received at the last evaluation and its
// stored tangential traction H (replaced here):
//   touching: F = penalty_contact(delta, n, v_i - v, dt, H) (contact/penalty.hpp), the spring energy
//             k delta^2 / 2 + |H|^2 / (2 k_t);
//   else:     F = 0, H = 0, no energy;
//   the interface power over the step, trapezoidal in the two evaluations' forces,
//             P = (F_prev + F) . (v_mean - v_i) / 2 [+ (F_prev - F) . (v_prev - v) / 4 off a steady path],
//   so that (t - t_prev) P is the interface work's increment (see grain_contact.hpp).
#include <cstdint>

#include "contact/penalty.hpp"
#include "core/hd.hpp"
#include "core/vec3.hpp"

namespace scribesph::contact {

// The grain's velocity at this evaluation and the last, as the works' trapezoids use them (computed
// on the host from the path, GrainPath::velocity, and passed to the device by value).
struct GrainStepMotion {
  Vec3 velocity;         // v = v(t)
  Vec3 mean_velocity;    // (v_prev + v) / 2, exactly v on a steady path
  Vec3 velocity_change;  // v_prev - v
  bool steady = true;    // v_prev == v: the second trapezoid term is left out (straight paths' bits)
};

inline GrainStepMotion grain_step_motion(const Vec3& last_velocity, const Vec3& velocity) {
  GrainStepMotion m;
  m.velocity = velocity;
  m.steady = last_velocity == velocity;
  m.mean_velocity = m.steady ? velocity : 0.5 * (last_velocity + velocity);
  m.velocity_change = last_velocity - velocity;
  return m;
}

// What contact_code says of a particle: 0 out of contact at both evaluations, 1 in contact now, 2
// only at the last evaluation (its interface power still counts; its force is zero now).
inline constexpr std::uint8_t contact_none = 0, contact_now = 1, contact_before = 2;

struct ParticleContact {
  Vec3 force;                    // on the particle, N
  double spring_energy = 0.0;    // J
  double interface_power = 0.0;  // W
  std::uint8_t code = contact_none;
};

SCRIBESPH_HD inline ParticleContact particle_contact(bool touching, double penetration, const Vec3& normal,
                                                     const Vec3& particle_velocity,
                                                     const Vec3& previous_force, const GrainStepMotion& m,
                                                     double dt, const PenaltyParameters& penalty,
                                                     Vec3& history) {
  ParticleContact r;
  r.code = (previous_force.x == 0.0 && previous_force.y == 0.0 && previous_force.z == 0.0) ? contact_none
                                                                                           : contact_before;
  if (touching) {
    const double k = penalty.normal_stiffness, kt = penalty.tangential_stiffness;
    const ContactForce c =
        penalty_contact(penetration, normal, particle_velocity - m.velocity, dt, history, penalty);
    history = c.tangential_history;
    r.force = c.force;
    r.spring_energy =
        0.5 * k * penetration * penetration + (kt > 0.0 ? 0.5 * norm2(c.tangential_history) / kt : 0.0);
    r.code = contact_now;
  } else {
    history = Vec3{};
  }
  r.interface_power = 0.5 * dot(previous_force + r.force, m.mean_velocity - particle_velocity);
  if (!m.steady) r.interface_power += 0.25 * dot(previous_force - r.force, m.velocity_change);
  return r;
}

}  // namespace scribesph::contact
