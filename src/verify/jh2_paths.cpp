// JH-2 material paths against closed forms: one material point of the registered model (the presets
// sic_matrix and sic_fiber) driven in slow uniaxial strain, as `scribesph material` drives it
// (d_xx = −rate, zero spin, ρ = ρ0 exp(rate t)).
//
// The closed form (SPEC.md's note on Table 1: the model's own HEL in uniaxial strain is not 11.7 GPa).
// At |d_xx| = 1/s the equivalent rate is 2/3 < EPSI, so R = 1. Elastically s = 2G e (2/3, −1/3, −1/3),
// so σ_mises = 2G|e|, with μ = exp(|e|) − 1 and P = K1 μ + K2 μ². Yield starts where
//   2G|e| = σ_HEL A (P(e)/P_HEL + T*)^N.
// Matrix (G = 170 GPa, T* = 3/28): the root is near |e| = 0.01335, where σ_xx = −(P + 2/3·2G|e|)
// ≈ −6.05 GPa, the SPEC's "about 6.1 GPa": the elastic path has P/σ_mises ≈ K1/2G = 0.65, the HEL
// point (P_HEL, σ_HEL) 0.99, so the path meets the intact surface far below the HEL.
// Fibre (G = 56.67 GPa, T* = 3/7): at e = 0 the strength is already 6.768 (3/7)^0.65 = 3.90 GPa, its
// slope 186 GPa exceeds 2G = 113 GPa, and for large |e| the strength grows like exp(1.3|e|): the
// fibre never yields in uniaxial strain.
//
// The constants are Table 1 written out (Li et al.; Johnson & Holmquist 1994), not read from the
// preset, so that a wrong preset fails too.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "material/registry.hpp"
#include "verify/jh2_paths.hpp"
#include "verify/problems.hpp"

namespace scribesph::verify {
namespace {

constexpr double table1_A = 0.96, table1_N = 0.65, table1_K1 = 220e9, table1_K2 = 361e9, table1_PHEL = 7e9;
constexpr double table1_sigma_hel = 1.5 * (11.7e9 - 7e9);  // 7.05 GPa
constexpr double matrix_G = 170e9, matrix_t_star = 0.75e9 / 7e9;
constexpr double fibre_G = 56.67e9, fibre_t_star = 3.0e9 / 7e9, fibre_density = 2370.0;

material::PointIncrement uniaxial_increment(double rate, double dt, double density) {
  material::PointIncrement inc;
  inc.rate_of_deformation = SymTensor3{-rate, 0, 0, 0, 0, 0};
  inc.dt = dt;
  inc.density = density;
  return inc;
}

}  // namespace

double jh2_uniaxial_yield_gap(double strain_magnitude, double shear_modulus, double t_star) {
  const double mu = std::exp(strain_magnitude) - 1.0;
  const double p = table1_K1 * mu + table1_K2 * mu * mu;
  return 2.0 * shear_modulus * strain_magnitude -
         table1_sigma_hel * table1_A * std::pow(p / table1_PHEL + t_star, table1_N);
}

UniaxialYield jh2_matrix_uniaxial_yield_closed_form() {
  // Bisection on [0.001, 0.05], which brackets the matrix's root.
  double lo = 0.001, hi = 0.05;
  if (!(jh2_uniaxial_yield_gap(lo, matrix_G, matrix_t_star) < 0.0 &&
        jh2_uniaxial_yield_gap(hi, matrix_G, matrix_t_star) > 0.0)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (jh2_uniaxial_yield_gap(mid, matrix_G, matrix_t_star) < 0.0 ? lo : hi) = mid;
  }
  const double e = 0.5 * (lo + hi);
  const double mu = std::exp(e) - 1.0;
  return {e, -(table1_K1 * mu + table1_K2 * mu * mu + 2.0 / 3.0 * 2.0 * matrix_G * e)};
}

namespace {

// The model driven in steps of 1e-5 at 1/s: the last elastic step is within one step of the root
// (tolerance 1.5 steps), and its σ_xx within 10 MPa of the closed form (dσ_xx/de ≈ K1 + 4G/3 =
// 447 GPa, so one step is 4.5 MPa).
std::vector<Check> jh2_matrix_uniaxial_yield(bool /*quick*/) {
  const UniaxialYield theory = jh2_matrix_uniaxial_yield_closed_form();
  const auto model = material::make_model("jh2", "sic_matrix", {}, "verify");
  const double rate = 1.0, dt = 1e-5, rho0 = model->reference_density();
  material::PointState s = model->initial_state();
  double yield_strain = std::numeric_limits<double>::quiet_NaN();
  double last_elastic_sigma_xx = std::numeric_limits<double>::quiet_NaN();
  for (int n = 1; n <= 3000; ++n) {
    const material::PointState before = s;
    const material::PointUpdate u =
        model->update(s, uniaxial_increment(rate, dt, rho0 * std::exp(rate * n * dt)));
    if (u.plastic_strain_increment > 0.0) {
      yield_strain = (n - 1) * dt;
      last_elastic_sigma_xx = before.stress().xx;
      break;
    }
  }
  const std::string none = std::isnan(yield_strain) ? "no yield within 3 % strain" : "";
  return {
      within("|e| at first yield", yield_strain, theory.strain_magnitude, 1.5 * dt, "", none),
      within("sigma_xx at the last elastic step", last_elastic_sigma_xx, theory.stress_xx, 10e6, "Pa", none)};
}

// The fibre to −30 % in steps of 1e-4: the closed-form gap stays negative along the whole path, and
// the model agrees (no plastic strain, no damage; s_xx = 4/3 G e to round-off: linear accumulation
// with zero spin).
std::vector<Check> jh2_fibre_uniaxial_elastic(bool /*quick*/) {
  double largest_gap = -std::numeric_limits<double>::infinity();
  for (double e = 0.0; e <= 0.5; e += 0.001)
    largest_gap = std::max(largest_gap, jh2_uniaxial_yield_gap(e, fibre_G, fibre_t_star));
  const auto model = material::make_model("jh2", "sic_fiber", {}, "verify");
  material::PointState s = model->initial_state();
  const double dt = 1e-4, strain = -0.3;
  for (int n = 1; n <= 3000; ++n)
    model->update(s, uniaxial_increment(1.0, dt, fibre_density * std::exp(n * dt)));
  const double elastic_sxx = 4.0 / 3.0 * fibre_G * strain;
  return {below("closed form: largest 2G|e| - sigma_y on |e| <= 0.5", largest_gap, 0.0, "Pa"),
          within("plastic strain at -30 %", s.effective_plastic_strain, 0.0, 0.0),
          within("damage at -30 %", s.damage, 0.0, 0.0),
          within("s_xx / (4/3 G e) at -30 %", s.deviatoric_stress.xx / elastic_sxx, 1.0, 1e-9, "",
                 fmt::format("s_xx = {:.6g} Pa", s.deviatoric_stress.xx))};
}

const bool registered = register_problems({
    {"jh2_matrix_yield", 10, "JH-2 SiC matrix, uniaxial strain: first yield against the closed-form root",
     &jh2_matrix_uniaxial_yield},
    {"jh2_fibre_elastic", 11, "JH-2 SiC fibre, uniaxial strain to -30 %: elastic, as the closed form says",
     &jh2_fibre_uniaxial_elastic},
});

}  // namespace
}  // namespace scribesph::verify
