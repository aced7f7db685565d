#include "material/homogenise.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::material {

ElasticModuli moduli_of(const Model& model) {
  return {model.bulk_modulus(), model.shear_modulus(), model.reference_density()};
}

ElasticModuli voigt_moduli(const ElasticModuli& f, const ElasticModuli& m, double phi) {
  const auto mix = [phi](double a, double b) { return phi * a + (1.0 - phi) * b; };
  return {mix(f.bulk, m.bulk), mix(f.shear, m.shear), mix(f.density, m.density)};
}

ElasticModuli reuss_moduli(const ElasticModuli& f, const ElasticModuli& m, double phi) {
  const auto mix = [phi](double a, double b) { return 1.0 / (phi / a + (1.0 - phi) / b); };
  return {mix(f.bulk, m.bulk), mix(f.shear, m.shear), phi * f.density + (1.0 - phi) * m.density};
}

ElasticModuli hill_moduli(const ElasticModuli& f, const ElasticModuli& m, double phi) {
  const ElasticModuli v = voigt_moduli(f, m, phi), r = reuss_moduli(f, m, phi);
  return {0.5 * (v.bulk + r.bulk), 0.5 * (v.shear + r.shear), v.density};
}

ElasticModuli with_spherical_pores(const ElasticModuli& s, double p) {
  const double k_star = 4.0 / 3.0 * s.shear;
  const double g_star = s.shear * (9.0 * s.bulk + 8.0 * s.shear) / (6.0 * (s.bulk + 2.0 * s.shear));
  return {s.bulk * (1.0 - p) / (1.0 + p * s.bulk / k_star), s.shear * (1.0 - p) / (1.0 + p * s.shear / g_star),
          (1.0 - p) * s.density};
}

std::unique_ptr<Model> homogenised_model(const Model& matrix, const ElasticModuli& mixture) {
  std::unique_ptr<Model> model = matrix.with_moduli(mixture.bulk, mixture.shear, mixture.density);
  if (!model) {
    throw InputError(fmt::format("the matrix's model '{}' has no homogenised form (only jh2 and elastic do): the "
                                 "coarse levels of a graded block with fibres or pores need one",
                                 matrix.name()));
  }
  return model;
}

}  // namespace scribesph::material
