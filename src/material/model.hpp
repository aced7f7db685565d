#pragma once
// The interface every material model implements: a point-wise update (state, increment) -> new state.
// Models are created by name through the registry (registry.hpp); a model lives in its own file and
// registers itself there, so adding a model is adding files.
#include <limits>
#include <string>
#include <string_view>

#include "material/point_state.hpp"

namespace scribesph::material {

class Model {
 public:
  virtual ~Model() = default;

  // The registry name: "elastic", "jh2", ...
  virtual std::string_view name() const = 0;
  virtual double reference_density() const = 0;  // ρ0, kg/m^3
  virtual double bulk_modulus() const = 0;        // small-strain K, Pa
  virtual double shear_modulus() const = 0;       // G, Pa
  // Longitudinal sound speed at the reference state, sqrt((K + 4G/3)/ρ0), m/s.
  virtual double reference_sound_speed() const = 0;

  // The state of an undeformed point.
  virtual PointState initial_state() const { return PointState{}; }

  // The flow strength σ_y (Pa) the model would use at `state`'s pressure and damage under the rate
  // of deformation d (for the driver's row 0 and for diagnostics); +inf for a model without
  // plasticity, 0 for a failed point.
  virtual double strength(const PointState& state, const SymTensor3& rate_of_deformation) const {
    (void)state;
    (void)rate_of_deformation;
    return std::numeric_limits<double>::infinity();
  }

  // Advances `state` from step n to n+1 (see each model's file for the equations).
  virtual PointUpdate update(PointState& state, const PointIncrement& increment) const = 0;
};

}  // namespace scribesph::material
