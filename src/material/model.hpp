#pragma once
// The interface every material model implements: a point-wise update (state, increment) -> new state.
// Models are created by name through the registry (registry.hpp); a model lives in its own file and
// registers itself there, so adding a model is adding files.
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

  // Advances `state` from step n to n+1 (see each model's file for the equations).
  virtual PointUpdate update(PointState& state, const PointIncrement& increment) const = 0;
};

}  // namespace scribesph::material
