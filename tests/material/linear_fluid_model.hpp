#pragma once
// A material model that exists only in the tests, written as docs/architecture.md's "Adding a
// material model" says a new model is written: its point model (a POD constants type and an
// SCRIBESPH_HD update), the CPU model that delegates to it, and its description (name, parameters,
// a preset, create). tests/material/test_model_list.cpp adds it to a list of models with one line
// and checks that the registry and the device dispatch built from that list find it.
//
// A linear fluid: no shear stress and P = K mu, mu = rho/rho0 - 1; sound speed sqrt(K/rho0).
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "core/hd.hpp"
#include "core/units.hpp"
#include "material/model.hpp"
#include "material/model_description.hpp"

namespace scribesph::test_models {

struct LinearFluidConstants {
  double bulk_modulus = 0.0;  // K, Pa
  double inv_density = 0.0;   // 1/rho0
  double sound_speed = 0.0;   // sqrt(K/rho0), m/s
};

SCRIBESPH_HD inline material::PointUpdate linear_fluid_point_update(const LinearFluidConstants& c,
                                                                    material::PointState& state,
                                                                    const material::PointIncrement& inc) {
  state.deviatoric_stress = SymTensor3{};
  state.pressure = c.bulk_modulus * (inc.density * c.inv_density - 1.0);
  material::PointUpdate out;
  out.sound_speed = c.sound_speed;
  out.strength = 0.0;
  return out;
}

// The point model for the device dispatch.
struct LinearFluidPoint {
  using Constants = LinearFluidConstants;
  SCRIBESPH_HD static material::PointUpdate update(const Constants& c, material::PointState& state,
                                                   const material::PointIncrement& inc) {
    return linear_fluid_point_update(c, state, inc);
  }
};

class LinearFluidModel final : public material::Model {
 public:
  // `on_device`: whether the model says it is LinearFluidPoint (false: a model only the CPU runs).
  LinearFluidModel(std::string name, double density, double bulk_modulus, bool on_device)
      : name_(std::move(name)), density_(density), on_device_(on_device) {
    c_.bulk_modulus = bulk_modulus;
    c_.inv_density = 1.0 / density;
    c_.sound_speed = std::sqrt(bulk_modulus / density);
  }

  std::string_view name() const override { return name_; }
  double reference_density() const override { return density_; }
  double bulk_modulus() const override { return c_.bulk_modulus; }
  double shear_modulus() const override { return 0.0; }
  double reference_sound_speed() const override { return c_.sound_speed; }
  double strength(const material::PointState&, const SymTensor3&) const override { return 0.0; }
  material::PointUpdate update(material::PointState& state,
                               const material::PointIncrement& inc) const override {
    return linear_fluid_point_update(c_, state, inc);
  }
  std::optional<material::DevicePoint> device_point() const override {
    if (!on_device_) return std::nullopt;
    return material::DevicePoint::of<LinearFluidPoint>(c_);
  }

 private:
  std::string name_;
  double density_;
  bool on_device_;
  LinearFluidConstants c_;
};

inline material::ModelDescription describe_fluid(const std::string& name, bool on_device) {
  using units::Dimension;
  material::ModelDescription d;
  d.name = name;
  d.summary = "linear fluid (tests only): no shear, P = K mu";
  d.parameters = {
      {"density", Dimension::density, "reference density rho0", std::nullopt, true},
      {"bulk_modulus", Dimension::pressure, "bulk modulus K", std::nullopt, true},
  };
  d.presets = {{"water", {{"density", 998.2}, {"bulk_modulus", 2.2e9}}}};
  d.create = [name, on_device](const material::ParameterSet& v) -> std::unique_ptr<material::Model> {
    return std::make_unique<LinearFluidModel>(name, v.at("density"), v.at("bulk_modulus"), on_device);
  };
  return d;
}

// The description functions of the list's entries: one the GPU backend runs, one it does not.
inline material::ModelDescription describe_linear_fluid() { return describe_fluid("linear_fluid", true); }
inline material::ModelDescription describe_linear_fluid_cpu() {
  return describe_fluid("linear_fluid_cpu", false);
}

}  // namespace scribesph::test_models
