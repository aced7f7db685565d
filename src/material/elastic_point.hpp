#pragma once
// The isotropic hypoelastic point update (material/elastic.hpp has the model) as a plain function
// of a POD parameter set, shared by the CPU model and the CUDA backend (src/gpu/):
//   s_{n+1} = s_n + dt (2G dev(d) + w s_n - s_n w),  P_{n+1} = K mu,  mu = rho_{n+1}/rho0 - 1.
#include <cmath>

#include "core/hd.hpp"
#include "material/point_state.hpp"

namespace scribesph::material {

struct ElasticConstants {
  double bulk_modulus = 0.0;  // K, Pa
  double two_g = 0.0;         // 2G, Pa
  double inv_density = 0.0;   // 1/rho0
  double sound_speed = 0.0;   // sqrt((K + 4G/3)/rho0), m/s
};

SCRIBESPH_HD inline PointUpdate elastic_point_update(const ElasticConstants& c, PointState& state,
                                                     const PointIncrement& inc) {
  // Jaumann rate: s_{n+1} = s_n + dt (2G dev(d) + w s_n - s_n w).
  const SymTensor3 rate = c.two_g * deviator(inc.rate_of_deformation) + jaumann_spin_terms(inc.spin, state.deviatoric_stress);
  state.deviatoric_stress += inc.dt * rate;
  // Linear pressure in mu = rho/rho0 - 1.
  state.pressure = c.bulk_modulus * (inc.density * c.inv_density - 1.0);

  PointUpdate out;
  out.sound_speed = c.sound_speed;
  out.strength = INFINITY;
  return out;
}

// The point model of the list's "elastic" entry (material/model_list.hpp), for the GPU dispatch.
struct ElasticPoint {
  using Constants = ElasticConstants;
  SCRIBESPH_HD static PointUpdate update(const Constants& c, PointState& state, const PointIncrement& inc) {
    return elastic_point_update(c, state, inc);
  }
};

}  // namespace scribesph::material
