#include "material/jh2.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "core/error.hpp"

namespace scribesph::material {
namespace {

using units::Dimension;

[[noreturn]] void reject(const char* name, double value, const char* reason) {
  throw InputError(fmt::format("{}: {}, got {}", name, reason, value));
}

}  // namespace

Jh2Parameters Jh2Parameters::from(const ParameterSet& v) {
  const auto get = [&v](const char* name) {
    const auto it = v.find(name);
    if (it == v.end()) throw InputError(fmt::format("{}: missing required parameter", name));
    return it->second;
  };
  Jh2Parameters p;
  p.A = get("A");
  p.B = get("B");
  p.C = get("C");
  p.M = get("M");
  p.N = get("N");
  p.EPSI = get("EPSI");
  p.SFMAX = get("SFMAX");
  p.BETA = get("BETA");
  p.D1 = get("D1");
  p.D2 = get("D2");
  p.HEL = get("HEL");
  p.PHEL = get("PHEL");
  p.K1 = get("K1");
  p.K2 = get("K2");
  p.K3 = get("K3");
  p.FS = get("FS");
  p.density = get("density");
  p.G = get("G");
  p.T = get("T");
  p.validate();
  return p;
}

void Jh2Parameters::validate() const {
  const struct {
    const char* name;
    double value;
  } all[] = {{"A", A},
             {"B", B},
             {"C", C},
             {"M", M},
             {"N", N},
             {"EPSI", EPSI},
             {"SFMAX", SFMAX},
             {"BETA", BETA},
             {"D1", D1},
             {"D2", D2},
             {"HEL", HEL},
             {"PHEL", PHEL},
             {"K1", K1},
             {"K2", K2},
             {"K3", K3},
             {"FS", FS},
             {"density", density},
             {"G", G},
             {"T", T}};
  for (const auto& [name, value] : all)
    if (!std::isfinite(value)) reject(name, value, "must be a finite number");

  // Positive: scales and exponents without which the model is undefined or meaningless.
  if (!(density > 0.0)) reject("density", density, "must be > 0");
  if (!(G > 0.0)) reject("G", G, "the shear modulus must be > 0");
  if (!(K1 > 0.0)) reject("K1", K1, "the bulk modulus K1 must be > 0");
  if (!(HEL > 0.0)) reject("HEL", HEL, "must be > 0");
  if (!(PHEL > 0.0)) reject("PHEL", PHEL, "must be > 0 (it normalises P and T)");
  if (!(PHEL < HEL)) {
    throw InputError(
        fmt::format("PHEL: must be < HEL, got PHEL = {} >= HEL = {} (sigma_HEL = 1.5 (HEL - PHEL) "
                    "normalises every strength and must be > 0)",
                    PHEL, HEL));
  }
  if (!(EPSI > 0.0)) reject("EPSI", EPSI, "the reference strain rate must be > 0");
  if (!(A > 0.0)) reject("A", A, "the intact strength coefficient must be > 0");
  if (!(N > 0.0)) reject("N", N, "the intact strength exponent must be > 0");
  if (!(M > 0.0)) reject("M", M, "the fractured strength exponent must be > 0");
  if (!(D1 > 0.0)) reject("D1", D1, "must be > 0 (the failure strain D1 (P* + T*)^D2 divides the damage)");
  // Non-negative.
  if (!(B >= 0.0)) reject("B", B, "the fractured strength coefficient must be >= 0");
  if (!(C >= 0.0)) reject("C", C, "the strain-rate coefficient must be >= 0");
  if (!(SFMAX >= 0.0)) reject("SFMAX", SFMAX, "the fractured strength cap must be >= 0");
  if (!(D2 >= 0.0)) reject("D2", D2, "the failure strain exponent must be >= 0");
  if (!(T >= 0.0)) reject("T", T, "the maximum tensile pressure must be >= 0");
  if (!(BETA >= 0.0 && BETA <= 1.0)) reject("BETA", BETA, "the bulking fraction must lie in [0, 1]");
  // K2, K3 may have any sign (EOS fits of some ceramics have K2 < 0); FS any sign (it picks the
  // failure criterion).
}

Jh2Model::Jh2Model(const Jh2Parameters& p)
    : p_(p),
      sigma_hel_(p.sigma_hel()),
      inv_phel_(1.0 / p.PHEL),
      t_star_(p.T / p.PHEL),
      two_g_(2.0 * p.G),
      inv_three_g_(1.0 / (3.0 * p.G)),
      inv_six_g_(1.0 / (6.0 * p.G)),
      inv_density_(1.0 / p.density) {}

double Jh2Model::reference_sound_speed() const {
  return jh2::sound_speed(0.0, p_.K1, p_.K2, p_.K3, p_.G, p_.density);
}

double Jh2Model::strength(const PointState& state, const SymTensor3& rate_of_deformation) const {
  if (state.failed) return 0.0;
  const double rate = jh2::rate_factor(jh2::equivalent_strain_rate(rate_of_deformation), p_.C, p_.EPSI);
  const double p_star = state.pressure * inv_phel_;
  return jh2::strength(sigma_hel_, state.damage, jh2::intact_strength(p_star, t_star_, p_.A, p_.N, rate),
                       jh2::fractured_strength(p_star, p_.B, p_.M, rate, p_.SFMAX));
}

// Long on purpose (82 lines): the return mapping reads best whole, SPEC.md's 11 numbered steps in
// order, and it runs per particle per step inside the solver's hottest loop.
PointUpdate Jh2Model::update(PointState& state, const PointIncrement& inc) const {
  PointUpdate out;

  // 1. Trial pressure from the EOS with the bulking pressure of step n.
  const double mu = inc.density * inv_density_ - 1.0;
  const double trial_pressure = jh2::eos_pressure(mu, state.bulking_pressure, p_.K1, p_.K2, p_.K3);
  // 11 (sound speed, needed on every path).
  out.sound_speed = jh2::sound_speed(mu, p_.K1, p_.K2, p_.K3, p_.G, p_.density);

  // 2. Tensile failure (FS < 0) at P* + T* < 0, with the undamaged T. A failed point (now or
  // before) carries no deviatoric stress and no tension (step 10's rule).
  if (state.failed || (p_.FS < 0.0 && trial_pressure * inv_phel_ + t_star_ < 0.0)) {
    state.failed = true;
    state.deviatoric_stress = SymTensor3{};
    state.pressure = std::max(trial_pressure, 0.0);
    return out;  // strength 0, no plastic strain
  }

  // 3. Tensile limit, shrinking with damage.
  const double damage_old = state.damage;
  const double pressure = jh2::limit_tension(trial_pressure, p_.T, damage_old);

  // 4. Deviatoric trial stress by the Jaumann rate.
  const SymTensor3 rate_dev = deviator(inc.rate_of_deformation);
  SymTensor3 s = state.deviatoric_stress;
  s += inc.dt * (two_g_ * rate_dev + jaumann_spin_terms(inc.spin, state.deviatoric_stress));

  // 5. Rate factor from the equivalent deviatoric strain rate.
  const double equivalent_rate = std::sqrt(2.0 / 3.0 * ddot(rate_dev, rate_dev));
  const double rate = jh2::rate_factor(equivalent_rate, p_.C, p_.EPSI);

  // 6. Strength at the pressure of step 3 and the damage of step n.
  const double p_star = pressure * inv_phel_;
  const double intact = jh2::intact_strength(p_star, t_star_, p_.A, p_.N, rate);
  const double fractured = jh2::fractured_strength(p_star, p_.B, p_.M, rate, p_.SFMAX);
  const double strength_old = jh2::strength(sigma_hel_, damage_old, intact, fractured);
  out.strength = strength_old;

  // 7. Radial return to the strength surface.
  const double trial_mises = std::sqrt(1.5 * ddot(s, s));
  double plastic_increment = 0.0;
  if (trial_mises > strength_old) {
    s *= strength_old / trial_mises;
    plastic_increment = (trial_mises - strength_old) * inv_three_g_;
  }

  // 8. Damage from the plastic strain increment; at P* + T* <= 0 any plastic flow fractures.
  double damage_new = damage_old;
  if (plastic_increment > 0.0) {
    const double x = p_star + t_star_;
    damage_new = x > 0.0 ? std::min(1.0, damage_old + plastic_increment /
                                                          jh2::failure_strain(p_star, t_star_, p_.D1, p_.D2))
                         : 1.0;
  }

  // 9. Bulking from the elastic energy lost as the strength dropped (same P and R), used from the
  // next step on. dU < 0 (fractured stronger than intact, possible only at very high pressure)
  // is taken as 0: the bulking pressure only grows.
  if (damage_new > damage_old && mu > 0.0) {
    const double strength_new = jh2::strength(sigma_hel_, damage_new, intact, fractured);
    const double energy_loss =
        std::max(0.0, (strength_old * strength_old - strength_new * strength_new) * inv_six_g_);
    state.bulking_pressure = jh2::bulking_pressure(mu, state.bulking_pressure, p_.K1, p_.BETA, energy_loss);
  }

  state.effective_plastic_strain += plastic_increment;
  state.damage = damage_new;
  out.plastic_strain_increment = plastic_increment;

  // 10. Plastic-strain failure (FS > 0).
  if (p_.FS > 0.0 && state.effective_plastic_strain > p_.FS) {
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

ModelDescription describe_jh2() {
  ModelDescription d;
  d.name = "jh2";
  d.summary = "Johnson-Holmquist-2 ceramic (JH 1994; as in LS-DYNA MAT_110), SPEC.md's 11-step update";
  const auto req = [](const char* name, Dimension dim, const char* text) {
    return ParameterSpec{name, dim, text, std::nullopt, true};
  };
  const auto def = [](const char* name, Dimension dim, const char* text, double value) {
    return ParameterSpec{name, dim, text, value, true};
  };
  d.parameters = {
      req("A", Dimension::dimensionless, "intact strength coefficient"),
      req("B", Dimension::dimensionless, "fractured strength coefficient"),
      req("C", Dimension::dimensionless, "strain-rate coefficient"),
      req("M", Dimension::dimensionless, "fractured strength pressure exponent"),
      req("N", Dimension::dimensionless, "intact strength pressure exponent"),
      def("EPSI", Dimension::rate, "reference strain rate", 1.0),
      req("SFMAX", Dimension::dimensionless, "cap of the normalised fractured strength"),
      def("BETA", Dimension::dimensionless, "bulking fraction of the lost elastic energy", 1.0),
      req("D1", Dimension::dimensionless, "failure strain coefficient"),
      req("D2", Dimension::dimensionless, "failure strain exponent"),
      req("HEL", Dimension::pressure, "Hugoniot elastic limit"),
      req("PHEL", Dimension::pressure, "pressure at the HEL"),
      req("K1", Dimension::pressure, "EOS coefficient K1 (bulk modulus)"),
      req("K2", Dimension::pressure, "EOS coefficient K2"),
      def("K3", Dimension::pressure, "EOS coefficient K3", 0.0),
      req("FS", Dimension::dimensionless, "failure: < 0 tensile, > 0 plastic strain, 0 off"),
      req("density", Dimension::density, "reference density rho0"),
      req("G", Dimension::pressure, "shear modulus"),
      req("T", Dimension::pressure, "maximum hydrostatic tension"),
  };

  // Li, Prinz, Liu, Mattfeld, Shih, "Experiment and smooth particle hydrodynamic modeling of
  // single-grain diamond scribing of SiCf/SiC", Table 1 (their refs [27, 28]), with FS = 0.2 as the
  // paper sets it for both phases. The model is Johnson & Holmquist 1994. The common constants:
  const ParameterSet common = {
      {"A", 0.96},      {"B", 0.35},    {"C", 0.09},  {"M", 1.00},  {"N", 0.65},     {"EPSI", 1.0},
      {"SFMAX", 0.132}, {"BETA", 1.00}, {"D1", 0.48}, {"D2", 0.48}, {"HEL", 11.7e9}, {"PHEL", 7.00e9},
      {"K1", 220e9},    {"K2", 361e9},  {"K3", 0.0},  {"FS", 0.2},
  };
  ParameterSet matrix = common;  // SiC matrix
  matrix["density"] = 3163.0;
  matrix["G"] = 170e9;
  matrix["T"] = 0.75e9;
  ParameterSet fiber = common;  // SiC fibre
  fiber["density"] = 2370.0;
  fiber["G"] = 56.67e9;
  fiber["T"] = 3.00e9;
  d.presets = {{"sic_matrix", matrix}, {"sic_fiber", fiber}};

  d.create = [](const ParameterSet& values) -> std::unique_ptr<Model> {
    return std::make_unique<Jh2Model>(Jh2Parameters::from(values));
  };
  return d;
}

namespace {
const bool registered = register_model(describe_jh2());
}  // namespace

}  // namespace scribesph::material
