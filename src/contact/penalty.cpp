#include "contact/penalty.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::contact {

ContactForce penalty_contact(double penetration, const Vec3& normal, const Vec3& relative_velocity, double dt,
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

double default_penalty_stiffness(double p_wave_modulus, double spacing, double scale) {
  if (!std::isfinite(p_wave_modulus) || p_wave_modulus <= 0.0) {
    throw InputError(
        fmt::format("contact: the workpiece modulus must be positive, got {} Pa", p_wave_modulus));
  }
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw InputError(fmt::format("tool.stiffness_scale: must be positive, got {}", scale));
  }
  constexpr double kappa = 1.0;
  return scale * kappa * p_wave_modulus * spacing;
}

PenaltyParameters default_penalty_parameters(double p_wave_modulus, double spacing, double friction,
                                             double scale) {
  if (!std::isfinite(friction) || friction < 0.0) {
    throw InputError(fmt::format("tool.friction: must be zero or positive, got {}", friction));
  }
  PenaltyParameters p;
  p.normal_stiffness = default_penalty_stiffness(p_wave_modulus, spacing, scale);
  p.tangential_stiffness = p.normal_stiffness;
  p.friction = friction;
  return p;
}

}  // namespace scribesph::contact
