#include "contact/penalty.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::contact {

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
