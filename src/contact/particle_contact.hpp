#pragma once
// One particle's response to the grain at one force evaluation: the contact law of
// contact/grain_contact.hpp for a single particle, written once (SCRIBESPH_HD) for the CPU solver's
// GrainContact::evaluate and the GPU backend's grain stage (gpu/backend.hpp), so that both do the
// same operations in the same order and `--device gpu-on-host` gives the CPU's bytes.
//
// Given whether the particle touches the grain (its centre inside, penetration delta > 0, outward
// normal n there), its velocity v_i, the grain's velocity v and its stored tangential traction H
// (replaced here):
//   touching: F = penalty_contact(delta, n, v_i - v, dt, H) (contact/penalty.hpp), the spring energy
//             k delta^2 / 2 + |H|^2 / (2 k_t);
//   else:     F = 0, H = 0, no energy.
#include "contact/penalty.hpp"
#include "core/hd.hpp"
#include "core/vec3.hpp"

namespace scribesph::contact {

struct ParticleContact {
  Vec3 force;                  // on the particle, N
  double spring_energy = 0.0;  // J
  bool touching = false;
};

SCRIBESPH_HD inline ParticleContact particle_contact(bool touching, double penetration, const Vec3& normal,
                                                     const Vec3& particle_velocity, const Vec3& grain_velocity,
                                                     double dt, const PenaltyParameters& penalty,
                                                     Vec3& history) {
  ParticleContact r;
  if (touching) {
    const double k = penalty.normal_stiffness, kt = penalty.tangential_stiffness;
    const ContactForce c =
        penalty_contact(penetration, normal, particle_velocity - grain_velocity, dt, history, penalty);
    history = c.tangential_history;
    r.force = c.force;
    r.spring_energy =
        0.5 * k * penetration * penetration + (kt > 0.0 ? 0.5 * norm2(c.tangential_history) / kt : 0.0);
    r.touching = true;
  } else {
    history = Vec3{};
  }
  return r;
}

}  // namespace scribesph::contact
