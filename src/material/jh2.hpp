#pragma once
// Johnson-Holmquist-2 ceramic model (Johnson & Holmquist 1994, "An improved computational
// constitutive model for brittle materials", AIP Conf. Proc. 309), exactly as SPEC.md's
// "JH-2 as we implement it" fixes it (11 steps; see Jh2Model::update and docs/materials.md).
//
// Units: SI throughout; pressure positive in compression; the normalised quantities
//   sigma* = sigma / sigma_HEL,  P* = P / P_HEL,  T* = T / P_HEL,  eps_rate* = eps_rate / EPSI,
// with sigma_HEL = 1.5 (HEL - P_HEL).
//
// The point-wise pieces are free functions below, so that tests (and other models) can call each
// one on its own; the model composes them.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "material/model.hpp"
#include "material/registry.hpp"

namespace scribesph::material {

// The 19 parameters, named as in the case file and in the paper's Table 1.
struct Jh2Parameters {
  double A = 0.0;      // intact strength coefficient
  double B = 0.0;      // fractured strength coefficient
  double C = 0.0;      // strain-rate coefficient
  double M = 0.0;      // fractured strength pressure exponent
  double N = 0.0;      // intact strength pressure exponent
  double EPSI = 1.0;   // reference strain rate eps_rate_0, 1/s
  double SFMAX = 0.0;  // cap of the normalised fractured strength sigma*_f,max
  double BETA = 1.0;   // fraction of lost elastic energy converted to bulking
  double D1 = 0.0;     // failure-strain coefficient
  double D2 = 0.0;     // failure-strain exponent
  double HEL = 0.0;    // Hugoniot elastic limit, Pa
  double PHEL = 0.0;   // pressure at the HEL, Pa
  double K1 = 0.0;     // EOS coefficients, Pa
  double K2 = 0.0;
  double K3 = 0.0;
  double FS = 0.0;       // failure criterion: < 0 tensile (step 2), > 0 plastic strain (step 10), 0 off
  double density = 0.0;  // rho0, kg/m^3
  double G = 0.0;        // shear modulus, Pa
  double T = 0.0;        // maximum hydrostatic tension, Pa

  // sigma_HEL = 1.5 (HEL - P_HEL): the equivalent stress at the HEL (uniaxial strain, elastic:
  // HEL = P_HEL + 2/3 sigma_HEL).
  double sigma_hel() const { return 1.5 * (HEL - PHEL); }

  // Reads every parameter from a resolved set and checks it; throws InputError "NAME: reason".
  static Jh2Parameters from(const ParameterSet& values);
  // The checks alone (the same as `from`).
  void validate() const;
};

namespace jh2 {

// Step 1, EOS (JH 1994 eq. 9-10 without bulking, plus the bulking pressure dP):
//   P = K1 mu + K2 mu^2 + K3 mu^3 + dP  for mu > 0 (compression),
//   P = K1 mu + dP                     for mu <= 0 (tension: only K1).
inline double eos_pressure(double mu, double bulking_pressure, double K1, double K2, double K3) {
  if (mu > 0.0) return mu * (K1 + mu * (K2 + mu * K3)) + bulking_pressure;
  return K1 * mu + bulking_pressure;
}

// Step 3, tensile limit: the pressure may not go below -T (1 - D).
inline double limit_tension(double trial_pressure, double T, double damage) {
  return std::max(trial_pressure, -T * (1.0 - damage));
}

// Step 5, equivalent strain rate of d: sqrt(2/3 dev(d):dev(d)).
inline double equivalent_strain_rate(const SymTensor3& rate_of_deformation) {
  const SymTensor3 e = deviator(rate_of_deformation);
  return std::sqrt(2.0 / 3.0 * ddot(e, e));
}

// Step 5, rate factor (JH 1994 eq. 2-3): R = 1 + C ln(eps_rate / EPSI) above EPSI, else 1 (so the
// strength never drops below its quasi-static value).
inline double rate_factor(double equivalent_rate, double C, double EPSI) {
  return equivalent_rate > EPSI ? 1.0 + C * std::log(equivalent_rate / EPSI) : 1.0;
}

// Step 6, normalised intact strength (JH 1994 eq. 2): sigma*_i = A (P* + T*)^N R, 0 if P* + T* <= 0.
// No cap on the intact strength (some codes apply SFMAX to it too; the SPEC does not).
inline double intact_strength(double p_star, double t_star, double A, double N, double rate) {
  const double x = p_star + t_star;
  return x > 0.0 ? A * std::pow(x, N) * rate : 0.0;
}

// Step 6, normalised fractured strength (JH 1994 eq. 3): sigma*_f = min(B (P*)^M R, SFMAX), 0 if
// P* <= 0. The cap applies after the rate factor.
inline double fractured_strength(double p_star, double B, double M, double rate, double SFMAX) {
  if (!(p_star > 0.0)) return 0.0;
  const double power = (M == 1.0) ? p_star : std::pow(p_star, M);
  return std::min(B * power * rate, SFMAX);
}

// Step 6, the flow strength in Pa: sigma_y = sigma_HEL [(1 - D) sigma*_i + D sigma*_f]
// (JH 1994 eq. 1).
inline double strength(double sigma_hel, double damage, double intact_star, double fractured_star) {
  return sigma_hel * ((1.0 - damage) * intact_star + damage * fractured_star);
}

// Step 8, plastic strain to fracture at constant pressure (JH 1994 eq. 5): D1 (P* + T*)^D2.
// Only meaningful for P* + T* > 0; the caller handles P* + T* <= 0 (damage goes to 1 at once).
inline double failure_strain(double p_star, double t_star, double D1, double D2) {
  return D1 * std::pow(p_star + t_star, D2);
}

// Step 9, bulking (JH 1994 eq. 11): the new bulking pressure from the old one and the elastic
// energy dU lost this step: dP_{n+1} = -K1 mu + sqrt((K1 mu + dP_n)^2 + 2 beta K1 dU).
inline double bulking_pressure(double mu, double bulking_old, double K1, double beta, double energy_loss) {
  const double k1mu = K1 * mu;
  const double a = k1mu + bulking_old;
  return -k1mu + std::sqrt(a * a + 2.0 * beta * K1 * energy_loss);
}

// Step 9, the lost elastic energy U = sigma^2 / 6G between the strengths before and after the
// damage increment.
inline double elastic_energy_loss(double strength_before, double strength_after, double G) {
  return (strength_before * strength_before - strength_after * strength_after) / (6.0 * G);
}

// Step 11, sound speed from the EOS tangent: sqrt((K1 + 2 K2 mu + 3 K3 mu^2 + 4G/3) / rho0) for
// mu > 0; for mu <= 0 the EOS is K1 mu, so its tangent is K1.
inline double sound_speed(double mu, double K1, double K2, double K3, double G, double density) {
  const double tangent = mu > 0.0 ? K1 + mu * (2.0 * K2 + 3.0 * K3 * mu) : K1;
  return std::sqrt(std::max(tangent + 4.0 / 3.0 * G, 0.0) / density);
}

}  // namespace jh2

class Jh2Model final : public Model {
 public:
  explicit Jh2Model(const Jh2Parameters& p);

  std::string_view name() const override { return "jh2"; }
  double reference_density() const override { return p_.density; }
  double bulk_modulus() const override { return p_.K1; }
  double shear_modulus() const override { return p_.G; }
  double reference_sound_speed() const override;
  const Jh2Parameters& parameters() const { return p_; }

  // sigma_y of step 6 at the state's pressure and damage, with the rate factor of d; 0 if failed.
  double strength(const PointState& state, const SymTensor3& rate_of_deformation) const override;

  // The SPEC's 11 steps; allocation-free. A point already failed, or failing in tension at step 2,
  // skips steps 3-9 and reports strength 0.
  PointUpdate update(PointState& state, const PointIncrement& increment) const override;

 private:
  Jh2Parameters p_;
  // Constants of the hot path, computed once.
  double sigma_hel_;
  double inv_phel_;
  double t_star_;
  double two_g_;
  double inv_three_g_;
  double inv_six_g_;
  double inv_density_;
};

// The registry entry ("jh2"): the 19 parameters, the presets sic_matrix and sic_fiber, the factory.
ModelDescription describe_jh2();

}  // namespace scribesph::material
