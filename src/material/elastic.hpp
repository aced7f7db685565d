#pragma once
// Isotropic hypoelastic solid: the Jaumann-rate deviatoric update and a linear pressure.
//   s_{n+1} = s_n + dt (2G dev(d) + w s_n - s_n w)
//   P_{n+1} = K mu,  mu = rho_{n+1}/rho0 - 1   (positive in compression)
// The pressure is linear in mu (not in ln(rho/rho0)): the same volumetric measure as JH-2's EOS, so
// the two models agree at small strain and the elastic model is JH-2 with K2 = K3 = 0 and no
// strength. Used for verification and for materials that stay elastic (e.g. a tool holder).
#include <optional>
#include <string_view>

#include "material/elastic_point.hpp"
#include "material/model.hpp"
#include "material/model_description.hpp"

namespace scribesph::material {

struct ElasticParameters {
  double density = 0.0;        // rho0, kg/m^3
  double bulk_modulus = 0.0;   // K, Pa
  double shear_modulus = 0.0;  // G, Pa

  // From a resolved parameter set holding density and exactly one of the pairs
  // (youngs_modulus, poisson_ratio) or (bulk_modulus, shear_modulus); throws InputError
  // "NAME: reason" otherwise or for out-of-range values.
  static ElasticParameters from(const ParameterSet& values);
};

// K and G from Young's modulus and Poisson's ratio: K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)).
constexpr double bulk_from_young(double youngs_modulus, double poisson_ratio) {
  return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio));
}
constexpr double shear_from_young(double youngs_modulus, double poisson_ratio) {
  return youngs_modulus / (2.0 * (1.0 + poisson_ratio));
}

// The elastic model's range, as a fraction of Young's modulus: a von Mises stress above
// elastic_range_fraction · E stops the run (Model::stress_limit). No solid stays elastic there
// (the theoretical strength of a perfect crystal is about E/10); the random-case soak's elastic
// blocks ploughed deep reach it before the contact ahead of the grain snaps (docs/robustness.md).
inline constexpr double elastic_range_fraction = 0.5;

class ElasticModel final : public Model {
 public:
  explicit ElasticModel(const ElasticParameters& p);

  std::string_view name() const override { return "elastic"; }
  double reference_density() const override { return p_.density; }
  double bulk_modulus() const override { return p_.bulk_modulus; }
  double shear_modulus() const override { return p_.shear_modulus; }
  double reference_sound_speed() const override;
  std::unique_ptr<Model> with_moduli(double bulk, double shear, double density) const override;
  // elastic_range_fraction of Young's modulus: a linear elastic law that neither yields nor fails,
  // stressed to a strain of that order, describes no solid (docs/robustness.md).
  double stress_limit() const override;
  std::string_view stress_limit_note() const override;

  PointUpdate update(PointState& state, const PointIncrement& increment) const override;
  // The POD form the shared update takes (material/elastic_point.hpp).
  const ElasticConstants& constants() const { return c_; }
  // `update` is ElasticPoint's, which the GPU backend runs.
  std::optional<DevicePoint> device_point() const override { return DevicePoint::of<ElasticPoint>(c_); }

 private:
  ElasticParameters p_;
  ElasticConstants c_;
};

// The registry entry ("elastic"): parameters, no presets, and the factory.
ModelDescription describe_elastic();

}  // namespace scribesph::material
