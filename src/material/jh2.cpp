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

Jh2Constants jh2_constants(const Jh2Parameters& p) {
  Jh2Constants c;
  c.A = p.A; c.B = p.B; c.C = p.C; c.M = p.M; c.N = p.N; c.EPSI = p.EPSI; c.SFMAX = p.SFMAX;
  c.BETA = p.BETA; c.D1 = p.D1; c.D2 = p.D2; c.K1 = p.K1; c.K2 = p.K2; c.K3 = p.K3; c.FS = p.FS;
  c.density = p.density; c.G = p.G; c.T = p.T;
  c.sigma_hel = p.sigma_hel();
  c.inv_phel = 1.0 / p.PHEL;
  c.t_star = p.T / p.PHEL;
  c.two_g = 2.0 * p.G;
  c.inv_three_g = 1.0 / (3.0 * p.G);
  c.inv_six_g = 1.0 / (6.0 * p.G);
  c.inv_density = 1.0 / p.density;
  return c;
}

Jh2Model::Jh2Model(const Jh2Parameters& p) : p_(p), c_(jh2_constants(p)) {}

std::unique_ptr<Model> Jh2Model::with_moduli(double bulk, double shear, double density) const {
  Jh2Parameters q = p_;
  const double scale = bulk / p_.K1;
  q.K1 = bulk;
  q.K2 = p_.K2 * scale;
  q.K3 = p_.K3 * scale;
  q.G = shear;
  q.density = density;
  q.validate();
  return std::make_unique<Jh2Model>(q);
}

double Jh2Model::reference_sound_speed() const {
  return jh2::sound_speed(0.0, p_.K1, p_.K2, p_.K3, p_.G, p_.density);
}

double Jh2Model::strength(const PointState& state, const SymTensor3& rate_of_deformation) const {
  if (state.failed) return 0.0;
  const double rate = jh2::rate_factor(jh2::equivalent_strain_rate(rate_of_deformation), p_.C, p_.EPSI);
  const double p_star = state.pressure * c_.inv_phel;
  return jh2::strength(c_.sigma_hel, state.damage, jh2::intact_strength(p_star, c_.t_star, p_.A, p_.N, rate),
                       jh2::fractured_strength(p_star, p_.B, p_.M, rate, p_.SFMAX));
}

PointUpdate Jh2Model::update(PointState& state, const PointIncrement& inc) const {
  return jh2_point_update(c_, state, inc);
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

}  // namespace scribesph::material
