#pragma once
// The blow-up check of one particle, written once for the CPU solver (sph::Solver::check_health) and
// the GPU backend (gpu::Backend::first_problem), so that both stop at the same particle and step.
//
// A particle is unhealthy when its position or velocity is not finite, or, while it is still in the
// sums (not eroded), when its stress is not finite, its density is not positive and finite, or its
// speed exceeds `speed_limit`, its material's (solver.max_speed_factor times c0), or its von Mises stress
// exceeds `stress_limit`, its material's range (material::Model::stress_limit; +inf for a model that
// yields).
#include <cmath>
#include <cstdint>

#include "core/hd.hpp"
#include "core/tensor.hpp"
#include "core/vec3.hpp"

namespace scribesph::sph {

enum class Health : std::uint8_t {
  ok,
  position,  // not finite
  velocity,  // not finite
  stress,    // not finite
  density,   // not positive and finite
  speed,     // above the limit
  range      // von Mises stress above the material's range
};

SCRIBESPH_HD inline Health particle_health(const Vec3& x, const Vec3& v, bool eroded, const SymTensor3& s,
                                          double density, double speed_limit, double stress_limit) {
  if (!std::isfinite(x.x + x.y + x.z)) return Health::position;
  if (!std::isfinite(v.x + v.y + v.z)) return Health::velocity;
  if (eroded) return Health::ok;
  if (!std::isfinite(s.xx + s.yy + s.zz + s.xy + s.yz + s.xz)) return Health::stress;
  if (!std::isfinite(density) || density <= 0.0) return Health::density;
  if (norm(v) > speed_limit) return Health::speed;
  if (von_mises(s) > stress_limit) return Health::range;
  return Health::ok;
}

}  // namespace scribesph::sph
