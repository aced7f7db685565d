#pragma once
// The JH-2 point update (SPEC.md's "JH-2 as we implement it", 11 steps; Johnson & Holmquist 1994)
// as a plain function of a POD parameter set, shared by the CPU model (material/jh2.hpp: Jh2Model
// delegates to it) and the CUDA backend (src/gpu/), with the free functions of each step.
#include <algorithm>
#include <cmath>

#include "core/hd.hpp"
#include "material/point_state.hpp"

namespace scribesph::material {

// The parameters (material/jh2.hpp: Jh2Parameters, the paper's Table 1) and the constants of the
// hot path derived from them (jh2_constants).
struct Jh2Constants {
  double A = 0.0, B = 0.0, C = 0.0, M = 0.0, N = 0.0, EPSI = 1.0, SFMAX = 0.0, BETA = 1.0, D1 = 0.0, D2 = 0.0;
  double K1 = 0.0, K2 = 0.0, K3 = 0.0, FS = 0.0, density = 0.0, G = 0.0, T = 0.0;
  double sigma_hel = 0.0;    // 1.5 (HEL - PHEL)
  double inv_phel = 0.0;     // 1 / PHEL
  double t_star = 0.0;       // T / PHEL
  double two_g = 0.0, inv_three_g = 0.0, inv_six_g = 0.0, inv_density = 0.0;
};

namespace jh2 {

// Step 1, EOS (JH 1994 eq. 9-10 without bulking, plus the bulking pressure dP):
//   P = K1 mu + K2 mu^2 + K3 mu^3 + dP  for mu > 0 (compression),
//   P = K1 mu + dP                     for mu <= 0 (tension: only K1).
SCRIBESPH_HD inline double eos_pressure(double mu, double bulking_pressure, double K1, double K2, double K3) {
  if (mu > 0.0) return mu * (K1 + mu * (K2 + mu * K3)) + bulking_pressure;
  return K1 * mu + bulking_pressure;
}

// Step 3, tensile limit: the pressure may not go below -T (1 - D).
SCRIBESPH_HD inline double limit_tension(double trial_pressure, double T, double damage) {
  return std::max(trial_pressure, -T * (1.0 - damage));
}

// Step 5, equivalent strain rate of d: sqrt(2/3 dev(d):dev(d)).
SCRIBESPH_HD inline double equivalent_strain_rate(const SymTensor3& rate_of_deformation) {
  const SymTensor3 e = deviator(rate_of_deformation);
  return std::sqrt(2.0 / 3.0 * ddot(e, e));
}

// Step 5, rate factor (JH 1994 eq. 2-3): R = 1 + C ln(eps_rate / EPSI) above EPSI, else 1 (so the
// strength never drops below its quasi-static value).
SCRIBESPH_HD inline double rate_factor(double equivalent_rate, double C, double EPSI) {
  return equivalent_rate > EPSI ? 1.0 + C * std::log(equivalent_rate / EPSI) : 1.0;
}

// Step 6, normalised intact strength (JH 1994 eq. 2): sigma*_i = A (P* + T*)^N R, 0 if P* + T* <= 0.
// No cap on the intact strength (some codes apply SFMAX to it too; the SPEC does not).
SCRIBESPH_HD inline double intact_strength(double p_star, double t_star, double A, double N, double rate) {
  const double x = p_star + t_star;
  return x > 0.0 ? A * std::pow(x, N) * rate : 0.0;
}

// Step 6, normalised fractured strength (JH 1994 eq. 3): sigma*_f = min(B (P*)^M R, SFMAX), 0 if
// P* <= 0. The cap applies after the rate factor.
SCRIBESPH_HD inline double fractured_strength(double p_star, double B, double M, double rate, double SFMAX) {
  if (!(p_star > 0.0)) return 0.0;
  const double power = (M == 1.0) ? p_star : std::pow(p_star, M);
  return std::min(B * power * rate, SFMAX);
}

// Step 6, the flow strength in Pa: sigma_y = sigma_HEL [(1 - D) sigma*_i + D sigma*_f]
// (JH 1994 eq. 1).
SCRIBESPH_HD inline double strength(double sigma_hel, double damage, double intact_star, double fractured_star) {
  return sigma_hel * ((1.0 - damage) * intact_star + damage * fractured_star);
}

// Step 8, plastic strain to fracture at constant pressure (JH 1994 eq. 5): D1 (P* + T*)^D2.
// Only meaningful for P* + T* > 0; the caller handles P* + T* <= 0 (damage goes to 1 at once).
SCRIBESPH_HD inline double failure_strain(double p_star, double t_star, double D1, double D2) {
  return D1 * std::pow(p_star + t_star, D2);
}

// Step 9, bulking (JH 1994 eq. 11): the new bulking pressure from the old one and the elastic
// energy dU lost this step: dP_{n+1} = -K1 mu + sqrt((K1 mu + dP_n)^2 + 2 beta K1 dU).
SCRIBESPH_HD inline double bulking_pressure(double mu, double bulking_old, double K1, double beta, double energy_loss) {
  const double k1mu = K1 * mu;
  const double a = k1mu + bulking_old;
  return -k1mu + std::sqrt(a * a + 2.0 * beta * K1 * energy_loss);
}

// Step 9, the lost elastic energy U = sigma^2 / 6G between the strengths before and after the
// damage increment.
SCRIBESPH_HD inline double elastic_energy_loss(double strength_before, double strength_after, double G) {
  return (strength_before * strength_before - strength_after * strength_after) / (6.0 * G);
}

// Step 11, sound speed from the EOS tangent: sqrt((K1 + 2 K2 mu + 3 K3 mu^2 + 4G/3) / rho0) for
// mu > 0; for mu <= 0 the EOS is K1 mu, so its tangent is K1.
SCRIBESPH_HD inline double sound_speed(double mu, double K1, double K2, double K3, double G, double density) {
  const double tangent = mu > 0.0 ? K1 + mu * (2.0 * K2 + 3.0 * K3 * mu) : K1;
  return std::sqrt(std::max(tangent + 4.0 / 3.0 * G, 0.0) / density);
}

}  // namespace jh2

// Kept whole, past the 80-line limit (the one exception scripts/check-function-length.sh allows):
// it is one pass over the JH-2 model, SPEC.md's 11 steps in their numbered order, and the CPU model
// (Jh2Model) and the GPU backend both run exactly this code. The steps share one set of values -- μ,
// the trial and limited pressures, the trial deviator, P*, both strengths, the plastic increment,
// the old and new damage -- and update the point's state as they go (bulking in step 9, plastic
// strain and damage before step 10, a failure's early return in steps 2 and 10); cut into
// functions, that state would be passed back and forth and the order of the equations would no
// longer show in one place. Each step's formula is already its own function above.
SCRIBESPH_HD inline PointUpdate jh2_point_update(const Jh2Constants& c, PointState& state, const PointIncrement& inc) {
  PointUpdate out;

  // 1. Trial pressure from the EOS with the bulking pressure of step n.
  const double mu = inc.density * c.inv_density - 1.0;
  const double trial_pressure = jh2::eos_pressure(mu, state.bulking_pressure, c.K1, c.K2, c.K3);
  // 11 (sound speed, needed on every path).
  out.sound_speed = jh2::sound_speed(mu, c.K1, c.K2, c.K3, c.G, c.density);

  // 2. Tensile failure (FS < 0) at P* + T* < 0, with the undamaged T. A failed point (now or
  // before) carries no deviatoric stress and no tension (step 10's rule).
  if (state.failed || (c.FS < 0.0 && trial_pressure * c.inv_phel + c.t_star < 0.0)) {
    state.failed = true;
    state.deviatoric_stress = SymTensor3{};
    state.pressure = std::max(trial_pressure, 0.0);
    return out;  // strength 0, no plastic strain
  }

  // 3. Tensile limit, shrinking with damage.
  const double damage_old = state.damage;
  const double pressure = jh2::limit_tension(trial_pressure, c.T, damage_old);

  // 4. Deviatoric trial stress by the Jaumann rate.
  const SymTensor3 rate_dev = deviator(inc.rate_of_deformation);
  SymTensor3 s = state.deviatoric_stress;
  s += inc.dt * (c.two_g * rate_dev + jaumann_spin_terms(inc.spin, state.deviatoric_stress));

  // 5. Rate factor from the equivalent deviatoric strain rate.
  const double equivalent_rate = std::sqrt(2.0 / 3.0 * ddot(rate_dev, rate_dev));
  const double rate = jh2::rate_factor(equivalent_rate, c.C, c.EPSI);

  // 6. Strength at the pressure of step 3 and the damage of step n.
  const double p_star = pressure * c.inv_phel;
  const double intact = jh2::intact_strength(p_star, c.t_star, c.A, c.N, rate);
  const double fractured = jh2::fractured_strength(p_star, c.B, c.M, rate, c.SFMAX);
  const double strength_old = jh2::strength(c.sigma_hel, damage_old, intact, fractured);
  out.strength = strength_old;

  // 7. Radial return to the strength surface.
  const double trial_mises = std::sqrt(1.5 * ddot(s, s));
  double plastic_increment = 0.0;
  if (trial_mises > strength_old) {
    s *= strength_old / trial_mises;
    plastic_increment = (trial_mises - strength_old) * c.inv_three_g;
  }

  // 8. Damage from the plastic strain increment; at P* + T* <= 0 any plastic flow fractures.
  double damage_new = damage_old;
  if (plastic_increment > 0.0) {
    const double x = p_star + c.t_star;
    damage_new = x > 0.0 ? std::min(1.0, damage_old + plastic_increment /
                                                          jh2::failure_strain(p_star, c.t_star, c.D1, c.D2))
                         : 1.0;
  }

  // 9. Bulking from the elastic energy lost as the strength dropped (same P and R), used from the
  // next step on. dU < 0 (fractured stronger than intact, possible only at very high pressure)
  // is taken as 0: the bulking pressure only grows.
  if (damage_new > damage_old && mu > 0.0) {
    const double strength_new = jh2::strength(c.sigma_hel, damage_new, intact, fractured);
    const double energy_loss =
        std::max(0.0, (strength_old * strength_old - strength_new * strength_new) * c.inv_six_g);
    state.bulking_pressure = jh2::bulking_pressure(mu, state.bulking_pressure, c.K1, c.BETA, energy_loss);
  }

  state.effective_plastic_strain += plastic_increment;
  state.damage = damage_new;
  out.plastic_strain_increment = plastic_increment;

  // 10. Plastic-strain failure (FS > 0).
  if (c.FS > 0.0 && state.effective_plastic_strain > c.FS) {
    state.failed = true;
    state.deviatoric_stress = SymTensor3{};
    state.pressure = std::max(trial_pressure, 0.0);
    return out;
  }

  // 11. Stress sigma = s - P I (PointState::stress()).
  state.deviatoric_stress = s;
  state.pressure = pressure;
  return out;
}

// The point model of the list's "jh2" entry (material/model_list.hpp), for the GPU dispatch.
struct Jh2Point {
  using Constants = Jh2Constants;
  SCRIBESPH_HD static PointUpdate update(const Constants& c, PointState& state, const PointIncrement& inc) {
    return jh2_point_update(c, state, inc);
  }
};

}  // namespace scribesph::material
