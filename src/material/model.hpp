#pragma once
// The interface every material model implements: a point-wise update (state, increment) -> new state.
// Models are created by name through the registry (registry.hpp), which is built from the list of
// models in model_list.hpp: a model lives in its own file, and adding one is that file and one line
// in the list (docs/architecture.md, "Adding a material model").
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "material/point_state.hpp"

namespace scribesph::material {

// Which POD point model (material/model_entry.hpp: a constants type and an SCRIBESPH_HD update) a
// model's update is, and its constants: what the GPU backend's dispatch needs of a CPU model
// (material/point_dispatch.hpp). Only `of` makes one, so the constants always match the point model.
class DevicePoint {
 public:
  template <class Point>
  static DevicePoint of(const typename Point::Constants& constants) {
    return DevicePoint(&id<Point>, &constants);
  }
  // The constants if this is Point's, else nullptr.
  template <class Point>
  const typename Point::Constants* constants_if() const {
    return point_ == &id<Point> ? static_cast<const typename Point::Constants*>(constants_) : nullptr;
  }

 private:
  DevicePoint(const void* point, const void* constants) : point_(point), constants_(constants) {}
  // One address per point model type: its identity, without RTTI.
  template <class Point>
  static constexpr char id = 0;
  const void* point_;
  const void* constants_;  // a Point::Constants, owned by the model
};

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

  // The von Mises stress (Pa) beyond which the model has left its range and the run stops
  // (sph::Solver::check_health; docs/robustness.md, "The elastic deep plough"): +inf for a model that
  // yields or fails, which bounds its own stress.
  virtual double stress_limit() const { return std::numeric_limits<double>::infinity(); }
  // What that limit is and what to do when a run reaches it, for the message that stops the run.
  virtual std::string_view stress_limit_note() const { return ""; }

  // Advances `state` from step n to n+1 (see each model's file for the equations).
  virtual PointUpdate update(PointState& state, const PointIncrement& increment) const = 0;

  // This model with other small-strain constants K, G and ρ0 and all else kept (a graded block's
  // homogenised coarse levels, material/homogenise.hpp); nullptr for a model that has no such form.
  virtual std::unique_ptr<Model> with_moduli(double bulk, double shear, double density) const {
    (void)bulk;
    (void)shear;
    (void)density;
    return nullptr;
  }

  // The point model that `update` is, for the GPU backend; none for a model only the CPU runs. The
  // constants live as long as the model.
  virtual std::optional<DevicePoint> device_point() const { return std::nullopt; }
};

}  // namespace scribesph::material
