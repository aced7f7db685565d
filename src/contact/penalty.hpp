#pragma once
// The point-wise contact law between one particle and the rigid grain: a penalty spring along the
// normal and Coulomb friction in the elastic-trial / return-mapping form (as in DEM and in the
// penalty contacts of explicit FE codes). A plain function of (state, increment), no particles.
//
// Normal:     F_n = k delta - c v_n, clipped at 0 (no adhesion); delta > 0 is the penetration depth
//             (minus the signed distance), v_n = v_rel . n the relative normal velocity (negative
//             while approaching). The damping c is 0 by default.
// Tangential: the stored traction F_t,old is turned into the current tangent plane (projected, then
//             rescaled to its old length, so a rotating normal does not bleed off stored traction);
//             trial F_t = F_t,old - k_t v_t dt with v_t the tangential relative velocity; if
//             |F_t| > mu F_n it is returned to the cone, F_t = mu F_n F_t/|F_t| (slip), else it is
//             kept (stick).
// The force on the particle is F_n n + F_t; on the grain it is minus that. Out of contact
// (delta <= 0) the force is zero and the history is cleared.
#include <algorithm>

#include "core/hd.hpp"
#include "core/vec3.hpp"

namespace scribesph::contact {

struct PenaltyParameters {
  double normal_stiffness = 0.0;      // k, N/m per particle
  double tangential_stiffness = 0.0;  // k_t, N/m per particle (default_penalty_parameters: k_t = k)
  double friction = 0.35;             // Coulomb coefficient mu
  double damping = 0.0;               // c, N s/m per particle
};

struct ContactForce {
  Vec3 force;                 // on the particle, N
  Vec3 tangential_history;    // F_t to store for the next step, N (in the tangent plane)
  double normal_force = 0.0;  // F_n >= 0, N
  bool slipping = false;
};

// `normal` is the grain's outward unit normal at the closest point; `relative_velocity` the
// particle's velocity minus the grain's.
// Shared by the CPU contact (contact/grain_contact) and the CUDA backend (src/gpu/).
SCRIBESPH_HD inline ContactForce penalty_contact(double penetration, const Vec3& normal, const Vec3& relative_velocity, double dt,
                                                  const Vec3& tangential_history, const PenaltyParameters& k) {
  ContactForce out;
  if (!(penetration > 0.0)) return out;  // separated: no force, history cleared
  const double normal_speed = dot(relative_velocity, normal);
  out.normal_force = std::max(0.0, k.normal_stiffness * penetration - k.damping * normal_speed);

  // Turn the stored traction into the current tangent plane, keeping its length.
  Vec3 stored = tangential_history - dot(tangential_history, normal) * normal;
  const double old_length = norm(tangential_history), projected_length = norm(stored);
  if (projected_length > 0.0) stored *= old_length / projected_length;

  const Vec3 tangential_velocity = relative_velocity - normal_speed * normal;
  Vec3 trial = stored - (k.tangential_stiffness * dt) * tangential_velocity;
  const double limit = k.friction * out.normal_force;
  const double trial_length = norm(trial);
  if (trial_length > limit) {
    trial = trial_length > 0.0 ? (limit / trial_length) * trial : Vec3{};
    out.slipping = true;
  }
  out.tangential_history = trial;
  out.force = out.normal_force * normal + trial;
  return out;
}


// The default penalty stiffness per particle, k = kappa * M * s with kappa = 1, M the P-wave modulus
// K + 4G/3 of the softest workpiece material and s the spacing: a contact spring as stiff as a column
// of material one particle across and one spacing long. A particle pressed with p s^2 then
// penetrates delta/s = p/M: at the Hugoniot elastic limit of the paper's SiC (11.7 GPa) 2.6 % of the
// spacing in the matrix (M = 447 GPa) and 4.0 % in the fibre (M = 296 GPa), under the 10 % asked
// for up to 2.5 HEL. The contact frequency sqrt(k/m), m = rho s^3, is sqrt(kappa) c/s, so at the CFL
// step dt = cfl h/c, omega dt = 1.3 sqrt(kappa) cfl: 0.72 at the default CFL 0.55, under the contact's
// own limit (GrainContact::stable_dt, measured in docs/stability.md), which only a larger
// tool.stiffness_scale reaches. docs/contact.md has the derivation. `scale` is tool.stiffness_scale.
double default_penalty_stiffness(double p_wave_modulus, double spacing, double scale = 1.0);

// k from default_penalty_stiffness, k_t = k, the friction coefficient and no damping.
PenaltyParameters default_penalty_parameters(double p_wave_modulus, double spacing, double friction,
                                             double scale = 1.0);

}  // namespace scribesph::contact
