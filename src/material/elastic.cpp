#include "material/elastic.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"

namespace scribesph::material {
namespace {

using units::Dimension;

bool has(const ParameterSet& v, const char* name) { return v.find(name) != v.end(); }

void require_positive(double value, const char* name) {
  if (!(value > 0.0)) throw InputError(fmt::format("{}: must be > 0, got {}", name, value));
}

}  // namespace

ElasticParameters ElasticParameters::from(const ParameterSet& v) {
  ElasticParameters p;
  if (!has(v, "density")) throw InputError("density: missing required parameter (kg/m^3)");
  p.density = v.at("density");
  require_positive(p.density, "density");

  const bool young = has(v, "youngs_modulus") || has(v, "poisson_ratio");
  const bool bulk = has(v, "bulk_modulus") || has(v, "shear_modulus");
  if (young && bulk) {
    throw InputError(fmt::format(
        "{}: give exactly one pair, (youngs_modulus, poisson_ratio) or (bulk_modulus, shear_modulus), "
        "not both",
        has(v, "bulk_modulus") ? "bulk_modulus" : "shear_modulus"));
  }
  if (!young && !bulk) {
    throw InputError(
        "youngs_modulus: missing; give (youngs_modulus, poisson_ratio) or (bulk_modulus, shear_modulus)");
  }
  if (young) {
    for (const char* name : {"youngs_modulus", "poisson_ratio"}) {
      if (!has(v, name)) {
        throw InputError(fmt::format("{}: missing; youngs_modulus and poisson_ratio go together", name));
      }
    }
    const double e = v.at("youngs_modulus");
    const double nu = v.at("poisson_ratio");
    require_positive(e, "youngs_modulus");
    // -1 < nu < 0.5 keeps both K and G positive (nu = 0.5 is incompressible: K infinite).
    if (!(nu > -1.0 && nu < 0.5)) {
      throw InputError(fmt::format("poisson_ratio: must lie in (-1, 0.5), got {}", nu));
    }
    p.bulk_modulus = bulk_from_young(e, nu);
    p.shear_modulus = shear_from_young(e, nu);
  } else {
    for (const char* name : {"bulk_modulus", "shear_modulus"}) {
      if (!has(v, name)) {
        throw InputError(fmt::format("{}: missing; bulk_modulus and shear_modulus go together", name));
      }
    }
    p.bulk_modulus = v.at("bulk_modulus");
    p.shear_modulus = v.at("shear_modulus");
    require_positive(p.bulk_modulus, "bulk_modulus");
    require_positive(p.shear_modulus, "shear_modulus");
  }
  return p;
}

ElasticModel::ElasticModel(const ElasticParameters& p) : p_(p) {
  c_.bulk_modulus = p.bulk_modulus;
  c_.two_g = 2.0 * p.shear_modulus;
  c_.inv_density = 1.0 / p.density;
  c_.sound_speed = std::sqrt((p.bulk_modulus + 4.0 / 3.0 * p.shear_modulus) / p.density);
}

double ElasticModel::reference_sound_speed() const { return c_.sound_speed; }

std::unique_ptr<Model> ElasticModel::with_moduli(double bulk, double shear, double density) const {
  return std::make_unique<ElasticModel>(ElasticParameters{.density = density, .bulk_modulus = bulk, .shear_modulus = shear});
}

std::string_view ElasticModel::stress_limit_note() const {
  return "half its Young's modulus: the 'elastic' model neither yields nor fails, and no solid stays elastic "
         "there; give the workpiece a model that does, such as jh2, or cut less deep; docs/robustness.md, "
         "\"The elastic deep plough\"";
}

double ElasticModel::stress_limit() const {
  const double k = p_.bulk_modulus, g = p_.shear_modulus;
  const double youngs = 9.0 * k * g / (3.0 * k + g);
  return elastic_range_fraction * youngs;
}

PointUpdate ElasticModel::update(PointState& state, const PointIncrement& inc) const {
  return elastic_point_update(c_, state, inc);
}

ModelDescription describe_elastic() {
  ModelDescription d;
  d.name = "elastic";
  d.summary = "isotropic hypoelastic solid (Jaumann rate), pressure K mu; from (E, nu) or (K, G)";
  d.parameters = {
      {"density", Dimension::density, "reference density rho0", std::nullopt, true},
      {"youngs_modulus", Dimension::pressure, "Young's modulus E (with poisson_ratio)", std::nullopt, false},
      {"poisson_ratio", Dimension::dimensionless, "Poisson's ratio nu (with youngs_modulus)", std::nullopt,
       false},
      {"bulk_modulus", Dimension::pressure, "bulk modulus K (with shear_modulus)", std::nullopt, false},
      {"shear_modulus", Dimension::pressure, "shear modulus G (with bulk_modulus)", std::nullopt, false},
  };
  d.create = [](const ParameterSet& values) -> std::unique_ptr<Model> {
    return std::make_unique<ElasticModel>(ElasticParameters::from(values));
  };
  return d;
}

}  // namespace scribesph::material
